#pragma once
// SIGINT and SIGTERM as requests to stop: the commands that honour them (animate, golden run,
// interactive) route both to a handler that only stores the signal, and check it between units
// of work, so nothing partial is left under a final name.

#include <csignal>

namespace phasespace::core {

/// Routes SIGINT and SIGTERM to `handler`; with `restart`, system calls they interrupt resume
/// (SA_RESTART), without it a blocking read returns at once.
inline void handle_stop_signals(void (*handler)(int), bool restart) {
    struct sigaction action {};
    action.sa_handler = handler;
    action.sa_flags = restart ? SA_RESTART : 0;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
}

}  // namespace phasespace::core

#include "core/stop.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <utility>

namespace phasespace::core {
namespace {

volatile std::sig_atomic_t g_signal = 0;  ///< the signal StopSignals caught; 0 = none
int g_wake[2] = {-1, -1};                 ///< the self-pipe the handler writes to
struct sigaction g_previous[2];
volatile std::sig_atomic_t g_second_ends = 0;  ///< a second signal ends the process
/// kill() targets of the running children (-group or pid; 0 = free), killed by a second signal
std::atomic<pid_t> g_children[16];
static_assert(std::atomic<pid_t>::is_always_lock_free, "read in a signal handler");

extern "C" void on_stop_signal(int sig) {
    const int saved = errno;
    if (g_signal != 0 && g_second_ends) {
        // the second signal: the children go first (they may be in groups of their own, which
        // the signal does not reach), then the process ends as the signal's default does
        for (std::atomic<pid_t>& child : g_children) {
            const pid_t target = child.load();
            if (target != 0) ::kill(target, SIGKILL);
        }
        struct sigaction fallback {};
        fallback.sa_handler = SIG_DFL;
        sigemptyset(&fallback.sa_mask);
        sigaction(sig, &fallback, nullptr);
        ::raise(sig);  // delivered when the handler returns
        return;
    }
    g_signal = sig;
    const char byte = 1;
    if (g_wake[1] >= 0) (void)!::write(g_wake[1], &byte, 1);
    errno = saved;
}

void install(const StopSignals::Options& o, struct sigaction* previous) {
    struct sigaction action {};
    action.sa_handler = on_stop_signal;
    action.sa_flags = o.restart ? SA_RESTART : 0;
    g_second_ends = o.second_signal_ends ? 1 : 0;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, previous ? &previous[0] : nullptr);
    sigaction(SIGTERM, &action, previous ? &previous[1] : nullptr);
}

}  // namespace

void register_child(pid_t target) {
    for (std::atomic<pid_t>& child : g_children) {
        pid_t free = 0;
        if (child.compare_exchange_strong(free, target)) return;
    }
}

void unregister_child(pid_t target) {
    for (std::atomic<pid_t>& child : g_children) {
        pid_t mine = target;
        if (child.compare_exchange_strong(mine, 0)) return;
    }
}

std::string signal_name(int signal) {
    if (signal == SIGINT) return "SIGINT";
    if (signal == SIGTERM) return "SIGTERM";
    return "signal " + std::to_string(signal);
}

Interrupted::Interrupted(int signal, const std::string& what)
    : Error("interrupted by " + signal_name(signal) + "; " + what, exit_code::signal_base + signal),
      what_(what) {}

void StopToken::throw_if_requested(const std::string& what) const {
    if (const int sig = signal(); sig != 0) throw Interrupted(sig, what);
}

StopSignals::StopSignals(Options options) : options_(options) {
    if (::pipe2(g_wake, O_CLOEXEC | O_NONBLOCK) != 0) {
        throw Error(std::string("cannot set up signal handling: ") + std::strerror(errno));
    }
    g_signal = 0;
    install(options_, g_previous);
}

StopSignals::~StopSignals() {
    sigaction(SIGINT, &g_previous[0], nullptr);
    sigaction(SIGTERM, &g_previous[1], nullptr);
    for (int& fd : g_wake) ::close(std::exchange(fd, -1));
    g_signal = 0;
}

StopToken StopSignals::token() const { return StopToken(&g_signal, g_wake[0]); }

int StopSignals::signal() const { return g_signal; }

int StopSignals::wake_fd() const { return g_wake[0]; }

void StopSignals::clear() {
    char drain[64];
    while (::read(g_wake[0], drain, sizeof drain) > 0) {
    }
    g_signal = 0;
    install(options_, nullptr);
}

}  // namespace phasespace::core

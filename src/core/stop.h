#pragma once
// SIGINT and SIGTERM as requests to stop. A command holds one StopSignals while it runs; the
// layers below poll the StopToken it hands out between units of work and end early, so that
// nothing partial is left under a final name. The command then exits 128 + the signal.

#include <sys/types.h>

#include <csignal>
#include <string>

#include "core/error.h"

namespace phasespace::core {

/// Thrown where a stop request is noticed: exit code 128 + signal, message
/// "interrupted by SIGINT; <what>".
class Interrupted : public Error {
  public:
    Interrupted(int signal, const std::string& what);
    int signal() const noexcept { return exit_code() - exit_code::signal_base; }
    /// What was left undone: the message after "interrupted by SIGINT; ".
    const std::string& what_undone() const noexcept { return what_; }

  private:
    std::string what_;
};

/// What the layers below a command poll: cheap to copy, async-signal-safe to set. A
/// default-constructed token never asks to stop.
class StopToken {
  public:
    StopToken() = default;
    explicit StopToken(const volatile std::sig_atomic_t* flag, int wake_fd = -1)
        : flag_(flag), wake_fd_(wake_fd) {}

    /// The signal that asked to stop (SIGINT or SIGTERM), 0 while none has.
    int signal() const noexcept { return flag_ != nullptr ? *flag_ : 0; }
    bool requested() const noexcept { return signal() != 0; }
    /// A descriptor that becomes readable once a stop is requested (for poll()), or -1.
    int wake_fd() const noexcept { return wake_fd_; }
    /// Throws Interrupted "interrupted by SIGINT; `what`" once a stop was requested.
    void throw_if_requested(const std::string& what) const;

  private:
    const volatile std::sig_atomic_t* flag_ = nullptr;
    int wake_fd_ = -1;
};

/// Catches SIGINT and SIGTERM for as long as it lives (one at a time in a process): the first
/// signal is recorded, makes wake_fd() readable and is seen by every token().
class StopSignals {
  public:
    struct Options {
        /// System calls the signal interrupts resume (SA_RESTART); without it a blocking read
        /// or poll returns at once with EINTR.
        bool restart = false;
        /// A second signal kills the registered children (register_child) and then has the
        /// default effect: the process ends at once, also in work that does not look at the
        /// token.
        bool second_signal_ends = true;
    };
    StopSignals() : StopSignals(Options{}) {}
    explicit StopSignals(Options options);
    ~StopSignals();
    StopSignals(const StopSignals&) = delete;
    StopSignals& operator=(const StopSignals&) = delete;

    StopToken token() const;
    /// The signal received (SIGINT or SIGTERM), 0 while none has come.
    int signal() const;
    /// A descriptor that becomes readable when a signal comes (for poll()).
    int wake_fd() const;
    /// Throws Interrupted "interrupted by SIGINT; `what`" once a signal has come.
    void check(const std::string& what) const { token().throw_if_requested(what); }
    /// Forgets the signal received and catches the next one again (an interactive session at
    /// a terminal, where Ctrl-C stops what runs, not the session).
    void clear();

  private:
    Options options_;
};

/// Records a running child for the second signal to kill: `target` is what kill() takes (the
/// pid, or minus the process group). At most 16 at a time; more are not recorded.
void register_child(pid_t target);
/// Forgets a child recorded by register_child (it has been reaped).
void unregister_child(pid_t target);

/// "SIGINT", "SIGTERM", else "signal N".
std::string signal_name(int signal);

}  // namespace phasespace::core

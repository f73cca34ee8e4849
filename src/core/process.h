#pragma once
// Child processes: started with posix_spawn (no fork of a process that holds threads and a GL
// context), waited for without polling (a pidfd), ended within a bound when a deadline passes
// or a stop is requested: SIGTERM, then SIGKILL after a grace period.

#include <sys/types.h>

#include <limits>
#include <string>
#include <vector>

#include "core/stop.h"

namespace phasespace::core {

struct SpawnOptions {
    std::vector<std::string> argv;  ///< argv[0] is searched on PATH when it has no '/'
    std::string working_dir;        ///< empty: the caller's
    int stdin_fd = -1;        ///< the child's stdin (the parent keeps its copy); -1: /dev/null
    std::string stdout_path;  ///< truncated and written; empty: /dev/null
    int stdout_fd = -1;       ///< the child's stdout (the parent keeps its copy); -1: stdout_path
    std::string stderr_path;  ///< likewise; empty: /dev/null
    bool stderr_to_stdout = false;   ///< stderr goes where stdout goes (stderr_path unused)
    bool own_process_group = false;  ///< a group of its own, so that ending it ends its children
    std::vector<std::string> environment;  ///< NAME=value entries; empty: the caller's
};

/// How a child ended.
struct ChildExit {
    enum class How { exited, signaled, timed_out, stopped };
    How how = How::exited;
    int code = 0;  ///< exit status (exited) or signal number (signaled); 0 for the others

    /// "exit code 3", "signal 9", "timed out", "stopped".
    std::string describe() const;
};

/// A running child process; ended (terminate()) if still running when destroyed.
class Child {
  public:
    /// Starts `options.argv`. Throws Error naming argv[0] when it cannot be started (a missing
    /// program is found at once: posix_spawn reports the exec failure).
    explicit Child(const SpawnOptions& options);
    ~Child();
    Child(const Child&) = delete;
    Child& operator=(const Child&) = delete;

    pid_t pid() const { return pid_; }

    /// Waits until the child exits, `timeout_seconds` pass, or `stop` asks to stop; in the two
    /// last cases the child is terminated (within `grace_seconds` + the time SIGKILL takes).
    ChildExit wait(double timeout_seconds = std::numeric_limits<double>::infinity(),
                   StopToken stop = {}, double grace_seconds = 2.0);

    /// SIGTERM to the child (its group when it has one), SIGKILL after `grace_seconds`, then
    /// the rest of its group; returns once it is reaped.
    ChildExit terminate(double grace_seconds = 2.0);

  private:
    /// Waits at most `seconds` for the exit (also on the stop token's wake descriptor); true
    /// when the child was reaped into `status_`.
    bool await(double seconds, const StopToken& stop);
    void signal_group(int sig) const;
    /// Forgets the pid (and its registration for the second signal) once it is reaped.
    void reaped();

    pid_t pid_ = -1;
    int pidfd_ = -1;
    bool group_ = false;
    int status_ = 0;
};

}  // namespace phasespace::core

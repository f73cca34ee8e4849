#include "core/process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

extern char** environ;

namespace phasespace::core {
namespace {

using Clock = std::chrono::steady_clock;

/// posix_spawn_file_actions_t, destroyed on every path.
struct FileActions {
    posix_spawn_file_actions_t actions;
    FileActions() { posix_spawn_file_actions_init(&actions); }
    ~FileActions() { posix_spawn_file_actions_destroy(&actions); }
};

void open_into(FileActions& fa, int fd, const std::string& path, int flags) {
    posix_spawn_file_actions_addopen(&fa.actions, fd, path.empty() ? "/dev/null" : path.c_str(),
                                     path.empty() ? flags & ~(O_CREAT | O_TRUNC) : flags, 0644);
}

}  // namespace

std::string ChildExit::describe() const {
    switch (how) {
        case How::exited:
            return "exit code " + std::to_string(code);
        case How::signaled:
            return "signal " + std::to_string(code);
        case How::timed_out:
            return "timed out";
        case How::stopped:
            return "stopped";
    }
    return "?";
}

Child::Child(const SpawnOptions& o) : group_(o.own_process_group) {
    if (o.argv.empty()) throw Error("cannot start a process: no command");
    std::vector<std::string> args = o.argv;
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);

    FileActions fa;
    if (o.stdin_fd >= 0) {
        posix_spawn_file_actions_adddup2(&fa.actions, o.stdin_fd, STDIN_FILENO);
    } else {
        open_into(fa, STDIN_FILENO, "", O_RDONLY);
    }
    const int out_flags = O_WRONLY | O_CREAT | O_TRUNC;
    if (o.stdout_fd >= 0) {
        posix_spawn_file_actions_adddup2(&fa.actions, o.stdout_fd, STDOUT_FILENO);
    } else {
        open_into(fa, STDOUT_FILENO, o.stdout_path, out_flags);
    }
    if (o.stderr_to_stdout) {
        posix_spawn_file_actions_adddup2(&fa.actions, STDOUT_FILENO, STDERR_FILENO);
    } else {
        open_into(fa, STDERR_FILENO, o.stderr_path, out_flags);
    }
    if (!o.working_dir.empty()) {
        posix_spawn_file_actions_addchdir_np(&fa.actions, o.working_dir.c_str());
    }
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    // The child starts with the default signal actions (SIGPIPE ignored here stays ignored
    // otherwise) and no blocked signals.
    sigset_t all, none;
    sigfillset(&all);
    sigemptyset(&none);
    posix_spawnattr_setsigdefault(&attr, &all);
    posix_spawnattr_setsigmask(&attr, &none);
    short flags = POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK;
    if (group_) {
        flags |= POSIX_SPAWN_SETPGROUP;
        posix_spawnattr_setpgroup(&attr, 0);
    }
    posix_spawnattr_setflags(&attr, flags);
    std::vector<std::string> env_strings = o.environment;
    std::vector<char*> env;
    for (std::string& e : env_strings) env.push_back(e.data());
    env.push_back(nullptr);
    char** envp = o.environment.empty() ? environ : env.data();
    const int err = ::posix_spawnp(&pid_, argv[0], &fa.actions, &attr, argv.data(), envp);
    posix_spawnattr_destroy(&attr);
    if (err != 0) {
        pid_ = -1;
        throw Error("cannot start " + o.argv[0] + ": " + std::strerror(err));
    }
    // -1 on kernels before 5.3: await() then waits in short steps (glibc 2.36's <sys/pidfd.h>
    // lacks extern "C", hence the system call)
    pidfd_ = static_cast<int>(::syscall(SYS_pidfd_open, pid_, 0));
    register_child(group_ ? -pid_ : pid_);
}

void Child::reaped() {
    unregister_child(group_ ? -pid_ : pid_);
    pid_ = -1;
}

Child::~Child() {
    if (pid_ > 0) terminate();
    if (pidfd_ >= 0) ::close(pidfd_);
}

void Child::signal_group(int sig) const {
    if (pid_ <= 0) return;
    ::kill(group_ ? -pid_ : pid_, sig);
}

bool Child::await(double seconds, const StopToken& stop) {
    const auto deadline =
        std::isfinite(seconds)
            ? Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(std::max(0.0, seconds)))
            : Clock::time_point::max();
    while (true) {
        const pid_t r = ::waitpid(pid_, &status_, WNOHANG);
        if (r == pid_) {
            reaped();
            return true;
        }
        if (r < 0 && errno != EINTR)
            throw Error("lost child process: " + std::string(std::strerror(errno)));
        if (stop.requested()) return false;
        const auto now = Clock::now();
        if (now >= deadline) return false;
        int ms = -1;
        if (deadline != Clock::time_point::max()) {
            const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - now).count();
            ms = static_cast<int>(std::min<long long>(left, 1 << 30));
        }
        pollfd fds[2] = {{pidfd_, POLLIN, 0}, {stop.wake_fd(), POLLIN, 0}};
        if (pidfd_ < 0) {
            // No pidfd: wait in short steps (the exit is noticed within 10 ms).
            ms = ms < 0 ? 10 : std::min(ms, 10);
            fds[0].fd = -1;
        }
        (void)::poll(fds, 2, ms);  // EINTR: look again
    }
}

ChildExit Child::wait(double timeout_seconds, StopToken stop, double grace_seconds) {
    if (pid_ <= 0) return {};
    if (await(timeout_seconds, stop)) {
        if (WIFSIGNALED(status_)) return {ChildExit::How::signaled, WTERMSIG(status_)};
        return {ChildExit::How::exited, WEXITSTATUS(status_)};
    }
    const bool stopped = stop.requested();
    terminate(grace_seconds);
    return {stopped ? ChildExit::How::stopped : ChildExit::How::timed_out, 0};
}

ChildExit Child::terminate(double grace_seconds) {
    if (pid_ <= 0) return {};
    const pid_t pid = pid_;
    signal_group(SIGTERM);
    if (!await(grace_seconds, {})) {
        signal_group(SIGKILL);
        while (::waitpid(pid_, &status_, 0) < 0 && errno == EINTR) {
        }
        reaped();
    }
    if (group_) ::kill(-pid, SIGKILL);  // what is left of its group
    if (WIFSIGNALED(status_)) return {ChildExit::How::signaled, WTERMSIG(status_)};
    return {ChildExit::How::exited, WEXITSTATUS(status_)};
}

}  // namespace phasespace::core

#pragma once
// Runs the phasespace executable as a child process without a shell, so that a crash shows as
// the signal it is, and lets tests signal it, wait for files and list what it left behind.

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "cli_test.h"

extern char** environ;

namespace phasespace::test {

/// A running `phasespace ARGS`, its stdout and stderr going to files.
struct Child {
    pid_t pid = -1;
    std::filesystem::path out, err;  ///< where its stdout and stderr go
};

/// How a child ended.
struct Outcome {
    bool signalled = false;  ///< killed by a signal (a crash: SIGSEGV, SIGABRT, ...)
    int signal = 0;
    int exit_code = -1;
    std::string out, err;
};

/// Starts `phasespace args...` in `cwd` (stdin /dev/null) with `env` (NAME=value) added to
/// the environment; its stdout and stderr go to `logs`/stdout and `logs`/stderr.
inline Child spawn_phasespace(const std::vector<std::string>& args,
                              const std::filesystem::path& cwd, const std::filesystem::path& logs,
                              const std::vector<std::string>& env = {}) {
    std::filesystem::create_directories(logs);
    Child c{-1, logs / "stdout", logs / "stderr"};
    std::vector<std::string> argv_s = {PHASESPACE_EXE};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::vector<std::string> env_s;
    for (char** e = environ; *e != nullptr; ++e) {
        const std::string entry = *e;
        const std::string name = entry.substr(0, entry.find('='));
        const bool replaced = std::any_of(env.begin(), env.end(), [&](const std::string& x) {
            return x.substr(0, x.find('=')) == name;
        });
        if (!replaced) env_s.push_back(entry);
    }
    env_s.insert(env_s.end(), env.begin(), env.end());
    std::vector<char*> envp;
    for (std::string& e : env_s) envp.push_back(e.data());
    envp.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, c.out.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, c.err.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addchdir_np(&fa, cwd.c_str());
    if (posix_spawn(&c.pid, argv[0], &fa, nullptr, argv.data(), envp.data()) != 0) c.pid = -1;
    posix_spawn_file_actions_destroy(&fa);
    return c;
}

/// Waits for `c` to end and collects what it printed.
inline Outcome wait_for(const Child& c) {
    Outcome o;
    int status = 0;
    while (c.pid > 0 && ::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
    }
    o.signalled = WIFSIGNALED(status);
    o.signal = o.signalled ? WTERMSIG(status) : 0;
    o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    o.out = read_text(c.out);
    o.err = read_text(c.err);
    return o;
}

/// Runs `phasespace args...` to its end (see spawn_phasespace).
inline Outcome run_to_end(const std::vector<std::string>& args, const std::filesystem::path& cwd,
                          const std::filesystem::path& logs,
                          const std::vector<std::string>& env = {}) {
    return wait_for(spawn_phasespace(args, cwd, logs, env));
}

/// Polls `done` every 10 ms for up to `limit` (a guard against a hang, not a speed check).
inline bool eventually(const std::function<bool()>& done,
                       std::chrono::seconds limit = std::chrono::seconds(120)) {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < deadline) {
        if (done()) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return done();
}

/// Every file and folder under `dir` (hidden ones too), relative to it, sorted.
inline std::vector<std::string> all_files(const std::filesystem::path& dir) {
    std::vector<std::string> out;
    std::error_code ec;
    if (!std::filesystem::exists(dir, ec)) return out;
    for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
        out.push_back(e.path().lexically_relative(dir).string());
    std::sort(out.begin(), out.end());
    return out;
}

/// The lines of `text` (without their newlines).
inline std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> out;
    std::size_t start = 0;
    while (start < text.size()) {
        std::size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        out.push_back(text.substr(start, end - start));
        start = end + 1;
    }
    return out;
}

}  // namespace phasespace::test

#pragma once
// Runs the phasespace executable the way a user does and captures what it prints.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace phasespace::test {

struct CommandResult {
    int exit_code = -1;
    std::string out, err;
};

inline std::string read_text(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

/// A fresh, empty folder under the build tree for one test.
inline std::filesystem::path scratch_dir(const std::string& name) {
    const std::filesystem::path dir =
        std::filesystem::path(PHASESPACE_BINARY_DIR) / "test-scratch" / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

/// Runs the shell command `cmd` with stdout and stderr captured through files `out` and `err`
/// in `dir`; the exit code is -1 when it did not exit normally (a signal).
inline CommandResult run_shell(const std::string& cmd, const std::filesystem::path& dir) {
    const std::string captured =
        cmd + " >'" + (dir / "out").string() + "' 2>'" + (dir / "err").string() + "'";
    const int status = std::system(captured.c_str());
    CommandResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = read_text(dir / "out");
    r.err = read_text(dir / "err");
    return r;
}

/// Runs `phasespace ARGS` (ARGS is shell syntax) with stdin from /dev/null.
inline CommandResult run_phasespace(const std::string& args) {
    const std::filesystem::path dir = scratch_dir("cmd-" + std::to_string(::getpid()));
    CommandResult r =
        run_shell(std::string("'") + PHASESPACE_EXE + "' " + args + " </dev/null", dir);
    std::filesystem::remove_all(dir);
    return r;
}

/// Number of lines in `text`.
inline int line_count(const std::string& text) {
    int n = 0;
    for (char c : text) n += c == '\n';
    return n;
}

}  // namespace phasespace::test

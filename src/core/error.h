#pragma once
// core: what every layer may use and nothing else does: errors and the one exit-code table,
// number formatting, text helpers (trim, UTF-8), the thread pool, child processes and the stop
// token of SIGINT/SIGTERM. It uses only the C++ and POSIX libraries.
//
// The one error policy: exceptions carry a user-facing, one-line message and the exit code
// `main` returns for them; internal invariants are PHASESPACE_CHECK (core/check.h), not these.

#include <stdexcept>
#include <string>

namespace phasespace {

/// Exit codes of every `phasespace` command: one table, the same meaning everywhere
/// (README "Exit codes"; changes are listed in the README's changelog).
namespace exit_code {
inline constexpr int ok = 0;             ///< success; compare: the images match; golden: all pass
inline constexpr int differs = 1;        ///< compare: the images differ; golden run: a case failed
inline constexpr int numerical = 1;      ///< a run-time numerical failure (Newton did not converge)
inline constexpr int usage = 2;          ///< bad usage or an invalid value (flag, scene, manifest)
inline constexpr int unreadable = 3;     ///< an input that cannot be read (image, manifest, file)
inline constexpr int unwritable = 4;     ///< an output that cannot be written (file, stdout, ...)
inline constexpr int failure = 5;        ///< the environment failed: GL set-up, ffmpeg, a child
inline constexpr int size_mismatch = 6;  ///< compare: image (or mask) sizes differ
inline constexpr int signal_base = 128;  ///< stopped by signal N: 128 + N (130 SIGINT, 143 SIGTERM)
}  // namespace exit_code

/// A failure the user can act on; `what()` is one line, `exit_code()` what `main` returns.
class Error : public std::runtime_error {
  public:
    explicit Error(const std::string& message, int code = exit_code::failure)
        : std::runtime_error(message), code_(code) {}
    int exit_code() const noexcept { return code_; }

  private:
    int code_;
};

/// An invalid value or option given by the user (exit code 2).
class InvalidInput : public Error {
  public:
    explicit InvalidInput(const std::string& message) : Error(message, exit_code::usage) {}
};

/// A numerical method that failed while running on valid input (exit code 1).
class NumericalFailure : public Error {
  public:
    explicit NumericalFailure(const std::string& message) : Error(message, exit_code::numerical) {}
};

/// An input that cannot be read (exit code 3).
class ReadError : public Error {
  public:
    explicit ReadError(const std::string& message) : Error(message, exit_code::unreadable) {}
};

/// An output that cannot be written (exit code 4).
class WriteError : public Error {
  public:
    explicit WriteError(const std::string& message) : Error(message, exit_code::unwritable) {}
};

}  // namespace phasespace

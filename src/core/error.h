#pragma once
// The one error policy: exceptions carry a user-facing, one-line message and the process exit
// code `main` returns for them. Internal invariants use assert, not these.

#include <stdexcept>
#include <string>

namespace phasespace {

/// Exit codes of the `phasespace` command (documented in the README).
namespace exit_code {
inline constexpr int ok = 0;
inline constexpr int failure = 1;  ///< I/O, GL or other runtime failure.
inline constexpr int usage = 2;    ///< Bad usage or an invalid value.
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

}  // namespace phasespace

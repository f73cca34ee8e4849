#pragma once
// PHASESPACE_CHECK(condition): an internal invariant. When it does not hold, the program has a
// bug (not the user's input): one line "phasespace: internal error: FILE:LINE: check `COND`
// failed" on stderr, then abort() (a core dump, a sanitizer's stack). Checked in every build.

#include <cstdio>
#include <cstdlib>

namespace phasespace::core {

[[noreturn]] inline void check_failed(const char* condition, const char* file, int line) noexcept {
    std::fprintf(stderr, "phasespace: internal error: %s:%d: check `%s` failed\n", file, line,
                 condition);
    std::fflush(stderr);
    std::abort();
}

}  // namespace phasespace::core

#define PHASESPACE_CHECK(condition)     \
    ((condition) ? static_cast<void>(0) \
                 : ::phasespace::core::check_failed(#condition, __FILE__, __LINE__))

/// PHASESPACE_DCHECK(condition): the same, in builds without NDEBUG only: for per-pixel and
/// per-sample accessors, where a check in every call would cost.
#ifdef NDEBUG
#define PHASESPACE_DCHECK(condition) static_cast<void>(0)
#else
#define PHASESPACE_DCHECK(condition) PHASESPACE_CHECK(condition)
#endif

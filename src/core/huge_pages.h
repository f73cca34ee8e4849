#pragma once
// Transparent huge pages for a large buffer about to be filled for the first time.

#include <cstddef>
#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace phasespace::core {

/// Asks the kernel to back the whole 2 MiB pages inside [p, p + bytes) with transparent huge
/// pages (madvise MADV_HUGEPAGE: Debian's kernels give them on request only) before they are
/// first touched: one page fault per 2 MiB instead of 512. A fault costs about 11 us on these
/// VMs, so a 10^7-spring column (80 MB, 20,000 faults) took 0.2 s to fill without it. Buffers
/// under 4 MiB, and systems without it, are left alone; nothing is touched or committed.
inline void advise_huge_pages(const void* p, std::size_t bytes) noexcept {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    constexpr std::uintptr_t huge = std::uintptr_t{2} << 20;
    if (p == nullptr || bytes < 2 * huge) return;
    const auto at = reinterpret_cast<std::uintptr_t>(p);
    const std::uintptr_t lo = (at + huge - 1) & ~(huge - 1), hi = (at + bytes) & ~(huge - 1);
    if (hi > lo) madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
#else
    (void)p, (void)bytes;
#endif
}

}  // namespace phasespace::core

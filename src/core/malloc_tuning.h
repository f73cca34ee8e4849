#pragma once
// Process-wide tuning done first thing in main() (phasespace and phasespace_bench).

#include <cstdint>
#include <cstdlib>

#if defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace phasespace {

/// Makes glibc's malloc keep and reuse the big buffers phasespace allocates over and over
/// (16 MiB RGBA frames and decoded images, GIF and video frames): by default a block of
/// 128 KiB or more is its own mmap, returned to the kernel when freed, so that every frame
/// pays its page faults again (4096 of them for 16 MiB, costly on a VM). Blocks up to 32 MiB
/// (glibc's largest threshold) now come from the heap, which is trimmed only past 512 MiB of
/// free space at its top and grows 64 MiB at a time. Images above 32 MiB are still mmaps.
///
/// And the first 256 MiB of the heap are asked to be backed by transparent huge pages
/// (madvise MADV_HUGEPAGE; Debian's kernels default to THP on madvise only): one fault per 2 MiB
/// instead of 512. A page fault costs about 11 us on these VMs, so the ensemble figure's PDF
/// (13 MB of draw list, 6 MB of trajectories) took 11,700 faults and 360 ms of CPU, and takes
/// 2,900 and 270 ms with it, as glibc's own glibc.malloc.hugetlb=1 tunable gives. Only
/// virtual space is reserved: what is never touched costs nothing. Elsewhere than glibc it
/// does nothing.
inline void tune_malloc() noexcept {
#if defined(__GLIBC__)
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
    // the next growth of the heap (forced by a block larger than any free one) reserves 256 MiB
    mallopt(M_TOP_PAD, 256 << 20);
    void* probe = std::malloc(4 << 20);
    if (probe != nullptr) {
        constexpr std::uintptr_t huge = 2 << 20;
        const auto lo = (reinterpret_cast<std::uintptr_t>(probe) + huge - 1) & ~(huge - 1);
        const auto hi = reinterpret_cast<std::uintptr_t>(sbrk(0)) & ~(huge - 1);
        // only where the probe came from the heap just grown by brk (not an allocator of its
        // own, as under AddressSanitizer, whose blocks lie elsewhere)
        if (hi > lo && hi - lo <= (std::uintptr_t{512} << 20))
            madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
        std::free(probe);
    }
    mallopt(M_TOP_PAD, 64 << 20);
#endif
}

}  // namespace phasespace

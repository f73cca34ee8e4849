#pragma once
// Process-wide tuning done first thing in main() (phasespace and phasespace_bench).

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace phasespace {

/// Makes glibc's malloc keep and reuse the big buffers phasespace allocates over and over
/// (16 MiB RGBA frames and decoded images, GIF and video frames): by default a block of
/// 128 KiB or more is its own mmap, returned to the kernel when freed, so that every frame
/// pays its page faults again (4096 of them for 16 MiB, costly on a VM). Blocks up to 32 MiB
/// (glibc's largest threshold) now come from the heap, which is trimmed only past 512 MiB of
/// free space at its top and grows 64 MiB at a time. Images above 32 MiB are still mmaps.
/// Elsewhere than glibc it does nothing.
inline void tune_malloc() noexcept {
#if defined(__GLIBC__)
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
    mallopt(M_TOP_PAD, 64 << 20);
#endif
}

}  // namespace phasespace

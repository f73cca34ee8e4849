#pragma once
// The io layer: images and the files they go to and come from. It owns the Image value type
// (this header), PNG encoding and decoding (png.h), animated GIF writing (gif.h) and files
// that appear under their name only when complete (atomic_file.h). It may use core alone:
// it knows pixels and bytes, not what they show.
//
// A small RGBA8 image value type: rows top-down, straight (not premultiplied) alpha.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/check.h"

namespace phasespace::io {

/// Asks the kernel to back the 2 MiB-aligned interior of [data, data + size) with transparent
/// huge pages (madvise MADV_HUGEPAGE; ignored where THP is off): a 16 MiB image is then 8 page
/// faults instead of 4096, which dominate the cost of filling a fresh buffer on a VM. Call it
/// before the first write. Does nothing below 4 MiB.
void advise_huge_pages(void* data, std::size_t size) noexcept;

/// The allocator of image pixels: default-initialises (a resize does not zero-fill, so a
/// decoder writes each byte once) and advises huge pages for large buffers.
template <class T>
struct PixelAllocator {
    using value_type = T;
    PixelAllocator() = default;
    template <class U>
    PixelAllocator(const PixelAllocator<U>&) noexcept {}
    T* allocate(std::size_t n) {
        T* p = std::allocator<T>{}.allocate(n);
        advise_huge_pages(p, n * sizeof(T));
        return p;
    }
    void deallocate(T* p, std::size_t n) noexcept { std::allocator<T>{}.deallocate(p, n); }
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        if constexpr (sizeof...(Args) == 0) {
            ::new (static_cast<void*>(p)) U;  // default-initialised: no zero-fill
        } else {
            ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
        }
    }
    /// Ends a pixel's lifetime: nothing to do for bytes (std::allocator_traits would otherwise
    /// call the trivial destructor in a loop that GCC 12 keeps: 4 M iterations per 1024² image).
    template <class U>
    void destroy(U* p) noexcept {
        if constexpr (!std::is_trivially_destructible_v<U>) p->~U();
    }
    friend bool operator==(const PixelAllocator&, const PixelAllocator&) = default;
};

/// The storage of Image pixels.
using PixelBuffer = std::vector<std::uint8_t, PixelAllocator<std::uint8_t>>;

/// Tag of the Image constructor that leaves the pixels unset (for decoders that write them all).
struct Uninitialized {
    explicit Uninitialized() = default;  // not from {}: Image(w, h, {}) stays the fill form
};
inline constexpr Uninitialized uninitialized{};

struct Rgba8 {
    std::uint8_t r = 0, g = 0, b = 0, a = 0;
    friend bool operator==(const Rgba8&, const Rgba8&) = default;
};

class Image {
  public:
    Image() = default;
    /// A width x height image filled with `fill`.
    Image(int width, int height, Rgba8 fill = {});
    /// A width x height image whose pixel bytes are indeterminate until written: every byte
    /// must be written before it is read.
    Image(int width, int height, Uninitialized);
    /// A width x height image that takes over `pixels` (4 * width * height bytes, RGBA rows
    /// top-down; its capacity may be larger, as a decoder's buffer). Throws InvalidInput for
    /// another size.
    static Image from_pixels(int width, int height, PixelBuffer pixels);
    // Out of line (image.cpp, at -O3): an inline copy compiled at -O1 (src/app) is a loop over
    // the bytes, and the linker may keep that copy for the whole program.
    ~Image();
    Image(const Image& other);
    Image& operator=(const Image& other);
    Image(Image&& other) noexcept;
    Image& operator=(Image&& other) noexcept;

    int width() const { return width_; }
    int height() const { return height_; }
    bool empty() const { return width_ == 0 || height_ == 0; }

    Rgba8 get(int x, int y) const {
        PHASESPACE_DCHECK(x >= 0 && x < width_ && y >= 0 && y < height_);
        const std::uint8_t* p = &pixels_[index(x, y)];
        return {p[0], p[1], p[2], p[3]};
    }
    void set(int x, int y, Rgba8 c) {
        PHASESPACE_DCHECK(x >= 0 && x < width_ && y >= 0 && y < height_);
        std::uint8_t* p = &pixels_[index(x, y)];
        p[0] = c.r, p[1] = c.g, p[2] = c.b, p[3] = c.a;
    }

    /// The pixels as 4 * width * height bytes, row after row from the top.
    std::span<std::uint8_t> bytes() { return pixels_; }
    std::span<const std::uint8_t> bytes() const { return pixels_; }

    friend bool operator==(const Image&, const Image&) = default;

  private:
    std::size_t index(int x, int y) const {
        return (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                static_cast<std::size_t>(x)) *
               4;
    }

    int width_ = 0;
    int height_ = 0;
    PixelBuffer pixels_;
};

}  // namespace phasespace::io

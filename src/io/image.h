#pragma once
// A small RGBA8 image value type: rows top-down, straight (not premultiplied) alpha.

#include <cassert>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace phasespace::io {

struct Rgba8 {
    std::uint8_t r = 0, g = 0, b = 0, a = 0;
    friend bool operator==(const Rgba8&, const Rgba8&) = default;
};

class Image {
  public:
    Image() = default;
    /// A width x height image filled with `fill`.
    Image(int width, int height, Rgba8 fill = {});

    int width() const { return width_; }
    int height() const { return height_; }
    bool empty() const { return width_ == 0 || height_ == 0; }

    Rgba8 get(int x, int y) const {
        assert(x >= 0 && x < width_ && y >= 0 && y < height_);
        const std::uint8_t* p = &pixels_[index(x, y)];
        return {p[0], p[1], p[2], p[3]};
    }
    void set(int x, int y, Rgba8 c) {
        assert(x >= 0 && x < width_ && y >= 0 && y < height_);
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
    std::vector<std::uint8_t> pixels_;
};

}  // namespace phasespace::io

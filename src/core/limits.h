#pragma once
// Sizes the output stages cannot exceed, in one place: the encoders check them where they
// write, and the scene parser checks a figure against them with the scene's file:line:column
// before anything runs.

#include <cstdint>
#include <limits>

namespace phasespace::limits {

/// The PNG encoder's raw image (4 bytes a pixel and one filter byte a row) must stay within
/// this many bytes (its buffers are indexed by int, with room for the deflate bound).
inline constexpr std::int64_t kMaxPngRawBytes = std::numeric_limits<int>::max() / 2;

/// A GIF's logical screen is at most this wide and tall (16-bit fields).
inline constexpr std::int64_t kMaxGifSide = 65535;

/// The PNG encoder accepts a width x height RGBA image.
constexpr bool png_encodable(std::int64_t width, std::int64_t height) {
    return width * height * 4 + height <= kMaxPngRawBytes;
}

}  // namespace phasespace::limits

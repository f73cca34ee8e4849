#pragma once
// The reference codec of the PNG tests, Debian's libstb-dev (stb_image, stb_image_write) behind
// our own two functions, compiled into the tests only: the encoder must write
// the bytes of stb_image_write (with libdeflate at phasespace's level behind it), and the
// decoder must give the pixels stb_image gives on well-formed files.

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "io/image.h"

namespace phasespace::io::test {

/// The PNG stb_image_write makes of `image` with filter type 0 and libdeflate level 1 (the
/// encoder phasespace used before its own): RGB when `rgb`, else RGBA.
std::vector<std::byte> stb_encode_png(const Image& image, bool rgb);

/// stb_image's RGBA8 decode of `png`, or nullopt where it refuses the file.
std::optional<Image> stb_decode_png(std::span<const std::byte> png);

}  // namespace phasespace::io::test

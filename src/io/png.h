#pragma once
// PNG files: deterministic, fast encoding (own chunk writer + libdeflate, the bytes
// stb_image_write would give with the same deflate) and decoding of any PNG into RGBA8 (a
// libdeflate fast path for 8-bit images, stb_image for the rest).

#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/image.h"

namespace phasespace::io {

/// Exit code of a PNG (or other image) that cannot be read.
inline constexpr int unreadable_image_exit_code = 3;

/// An input image that cannot be read; `reason()` says why, `what()` names the file.
class UnreadableImage : public Error {
  public:
    enum class Reason {
        missing,    ///< the file does not exist or cannot be opened
        not_png,    ///< the bytes do not start with the PNG signature
        truncated,  ///< the chunk structure ends before IEND
        corrupt,    ///< complete but undecodable (bad header, zlib stream, ...)
    };
    UnreadableImage(Reason reason, const std::string& message)
        : Error(message, unreadable_image_exit_code), reason_(reason) {}
    Reason reason() const noexcept { return reason_; }

  private:
    Reason reason_;
};

struct PngOptions {
    /// Store an image whose alpha is 255 everywhere as RGB (colour type 2); decoding gives the
    /// same RGBA8 image back. A quarter less to deflate: on the 1024x1024 figure of
    /// tests/benchmarks/png_bench.cpp 9.4 ms instead of 10.6 ms and 3% fewer bytes. Off by
    /// default (the files `render` writes keep their bytes); `animate`'s PNG frames use it.
    bool rgb_when_opaque = false;
};

/// The PNG file bytes of `image` (rows top-down). Same image and options -> same bytes.
/// Throws InvalidInput for an empty image.
std::vector<std::byte> encode_png(const Image& image, const PngOptions& options = {});

/// Writes `image` as a PNG to `path` atomically (see AtomicFile); throws phasespace::Error
/// naming the path on failure, leaving no partial or temporary file behind.
void write_png(const std::filesystem::path& path, const Image& image,
               const PngOptions& options = {});

/// Decodes PNG bytes (grey, grey+alpha, RGB, RGBA, palette; 1 to 16 bit; interlaced or not)
/// into RGBA8; `name` is used in error messages. Throws UnreadableImage, also for an image of
/// more than 2^28 pixels (16384 x 16384), rejected from its header before anything is
/// allocated, and for a palette index beyond the PLTE. 8-bit non-interlaced images take a fast
/// path (libdeflate, own unfiltering); the rest, and anything that path declines, stb_image.
Image decode_png(std::span<const std::byte> bytes, const std::string& name = "<memory>");

namespace detail {

/// decode_png's fast path alone (for tests and the fuzzer): the same structure checks and
/// messages, then the image, or nullopt where it declines (a layout it does not decode, or an
/// image data stream that does not inflate cleanly to exactly the size of the header).
/// Throws UnreadableImage as decode_png, and for a palette index beyond the PLTE.
std::optional<Image> decode_png_fast(std::span<const std::byte> bytes, const std::string& name);

/// decode_png's stb_image path alone (for tests and the fuzzer), after the same structure checks.
Image decode_png_stb(std::span<const std::byte> bytes, const std::string& name);

}  // namespace detail

/// Reads the PNG file at `path` into RGBA8; throws UnreadableImage naming the file.
Image read_png(const std::filesystem::path& path);

}  // namespace phasespace::io

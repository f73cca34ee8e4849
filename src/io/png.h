#pragma once
// PNG files: deterministic, fast encoding (own chunk writer + libdeflate, the bytes
// stb_image_write would give with the same deflate) and decoding of any PNG into RGBA8 (own
// chunk-structure checks for one-line messages, then libspng, which is made for untrusted files).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/image.h"

namespace phasespace::io {

/// An input image that cannot be read (exit code 3, exit_code::unreadable); `reason()` says why,
/// `what()` names the file.
class UnreadableImage : public ReadError {
  public:
    enum class Reason {
        missing,    ///< the file does not exist or cannot be opened
        not_png,    ///< the bytes do not start with the PNG signature
        truncated,  ///< the chunk structure ends before IEND
        corrupt,    ///< complete but undecodable (bad header, zlib stream, ...)
    };
    UnreadableImage(Reason reason, const std::string& message)
        : ReadError(message), reason_(reason) {}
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
    /// Deflate with the run encoder of io/run_deflate.h (copies of the pixel to the left or
    /// above, one fixed-Huffman block) instead of libdeflate: the same pixels, other bytes. On a
    /// 1920 x 1080 animation frame several times faster and a few times larger (README,
    /// Performance); `animate`'s PNG frames use it, figures keep libdeflate.
    bool run_deflate = false;
};

/// The PNG file bytes of `image` (rows top-down). Same image and options -> same bytes.
/// Throws InvalidInput for an empty image.
std::vector<std::byte> encode_png(const Image& image, const PngOptions& options = {});

/// Writes `image` as a PNG to `path` atomically (see AtomicFile); throws phasespace::Error
/// naming the path on failure, leaving no partial or temporary file behind.
void write_png(const std::filesystem::path& path, const Image& image,
               const PngOptions& options = {});

/// Decodes PNG bytes (grey, grey+alpha, RGB, RGBA, palette; 1 to 16 bit, 16-bit samples cut to
/// their high byte; interlaced or not; tRNS applied) into RGBA8; `name` is used in error
/// messages. Throws UnreadableImage, also for an image of more than 2^28 pixels (16384 x 16384)
/// or more than 2^24 pixels a side, rejected from its header before anything is allocated, and
/// for a palette index beyond the PLTE. The chunks' CRCs are checked, the zlib stream's Adler-32
/// is not (as stb_image and browsers): a bad one still gives the pixels. Safe to call from
/// several threads at once.
Image decode_png(std::span<const std::byte> bytes, const std::string& name = "<memory>");

/// The bytes of the PNG file at `path` (`name` in messages, the path when empty), read through
/// the bounded reader (core/bounded_read.h): the signature and IHDR are read first and the
/// file may hold no more than the header's pixels can need; a FIFO or pipe works.
std::vector<std::byte> read_png_bytes(const std::filesystem::path& path,
                                      const std::string& name = "");

/// The IHDR fields of a PNG file: what a frame must share with the first of a sequence.
struct PngHeader {
    std::uint32_t width = 0, height = 0;
    unsigned bit_depth = 0, colour_type = 0;
    bool operator==(const PngHeader&) const = default;
};

/// Reads only the signature and IHDR of the PNG file at `path` (33 bytes, whatever the file's
/// size: a device or a huge file costs nothing); throws UnreadableImage naming the file for a
/// file that cannot be opened, is not a PNG or starts with no valid IHDR.
PngHeader read_png_header(const std::filesystem::path& path);

/// Reads the PNG file at `path` into RGBA8; throws UnreadableImage naming the file.
Image read_png(const std::filesystem::path& path);

}  // namespace phasespace::io

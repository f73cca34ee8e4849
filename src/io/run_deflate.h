#pragma once
// A zlib stream for PNG rows made of runs: one fixed-Huffman deflate block whose matches copy
// either the pixel to the left or the row above, found by comparing words, never by hashing.
// Several times faster than libdeflate's fastest level on figure-like images (flat areas, thin
// lines), whose unchanged areas are such copies; noise costs at most 9 bits a byte.

#include <cstddef>
#include <cstdint>

namespace phasespace::io {

/// The most bytes run_deflate_zlib() writes for `raw` input bytes.
std::size_t run_deflate_bound(std::size_t raw);

/// Writes the zlib stream (RFC 1950, one fixed-Huffman RFC 1951 block) of `raw` bytes of PNG
/// rows to `out` (at least run_deflate_bound(raw) bytes) and returns its length. Matches have
/// distance `pixel_bytes` (the pixel to the left, 1 ... 8) or `row_bytes` (the pixel above,
/// at most 32768: deflate's window); a wider row uses left copies only. Same input, same bytes.
std::size_t run_deflate_zlib(const std::uint8_t* raw, std::size_t raw_size, std::size_t pixel_bytes,
                             std::size_t row_bytes, std::uint8_t* out);

}  // namespace phasespace::io

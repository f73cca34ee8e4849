#pragma once
// Internal: the deflate hook stb_image_write calls (STBIW_ZLIB_COMPRESS) and its CRC (STBIW_CRC32).
// Only src/io/stb_impl.cpp and src/io/png.cpp include this.

namespace phasespace::io::detail {

/// zlib-wrapped deflate of `data` (`data_len` bytes) with libdeflate; returns a malloc'ed buffer
/// of `*out_len` bytes (freed by stb with free()), or nullptr on failure. `quality` (stb's
/// process-wide level) is ignored: the level is fixed (see png.cpp), so output is deterministic.
unsigned char* zlib_compress(unsigned char* data, int data_len, int* out_len, int quality);

/// CRC-32 of `len` bytes (PNG chunk CRC), computed by libdeflate.
unsigned int crc32(unsigned char* buffer, int len);

}  // namespace phasespace::io::detail

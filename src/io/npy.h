#pragma once
// NPY files (NumPy's format 1.0: the magic "\x93NUMPY", version 1 0, a little-endian uint16
// header length and a Python dict literal padded with spaces to a multiple of 64 bytes, then
// the raw C-order data), written as a stream: the header first, the records after it.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace phasespace::io {

/// One field of a structured NPY dtype: a name and a NumPy type string ("<f8", "<i8", "|S32").
struct NpyField {
    std::string name;
    std::string type;
};

/// The bytes of one field of a type string: 8 for "<f8" and "<i8", N for "|SN".
std::size_t npy_type_size(std::string_view type);

/// The header of a 1-D structured array of `records` records of `fields`, C order: magic,
/// version 1.0, length, dict and padding, a multiple of 64 bytes in all.
std::string npy_header(const std::vector<NpyField>& fields, std::uint64_t records);

/// What npy_parse_header() reads back from a header npy_header() wrote.
struct NpyHeader {
    std::string descr;          ///< the dict's 'descr' text as written
    std::uint64_t records = 0;  ///< the shape's one entry
    std::size_t header_bytes = 0;
};

/// Reads the header of a 1-D structured NPY file this module wrote; throws ReadError naming
/// `file` when the bytes are not one (other NPY files are not read: merge needs only ours).
NpyHeader npy_parse_header(std::string_view bytes, const std::filesystem::path& file);

}  // namespace phasespace::io

#include "io/npy.h"

#include <charconv>

#include "core/check.h"
#include "core/error.h"

namespace phasespace::io {

namespace {

constexpr std::string_view kMagic{"\x93NUMPY\x01\x00", 8};

std::string descr_text(const std::vector<NpyField>& fields) {
    std::string d = "[";
    for (std::size_t i = 0; i < fields.size(); ++i) {
        if (i > 0) d += ", ";
        d += "('";
        d += fields[i].name;
        d += "', '";
        d += fields[i].type;
        d += "')";
    }
    d += "]";
    return d;
}

}  // namespace

std::size_t npy_type_size(std::string_view type) {
    PHASESPACE_CHECK(type.size() >= 3);
    std::size_t n = 0;
    std::from_chars(type.data() + 2, type.data() + type.size(), n);
    return n;
}

std::string npy_header(const std::vector<NpyField>& fields, std::uint64_t records) {
    std::string dict = "{'descr': " + descr_text(fields) + ", 'fortran_order': False, 'shape': (";
    dict += std::to_string(records);
    dict += ",), }";
    // magic (8) + length (2) + dict + padding + '\n' is a multiple of 64
    const std::size_t unpadded = kMagic.size() + 2 + dict.size() + 1;
    dict.append((64 - unpadded % 64) % 64, ' ');
    dict.push_back('\n');
    PHASESPACE_CHECK(dict.size() <= 0xffff);
    std::string out(kMagic);
    out.push_back(static_cast<char>(dict.size() & 0xff));
    out.push_back(static_cast<char>(dict.size() >> 8));
    out += dict;
    return out;
}

NpyHeader npy_parse_header(std::string_view bytes, const std::filesystem::path& file) {
    const auto bad = [&](const std::string& why) {
        return ReadError(file.string() + ": not an NPY file of phasespace simulate (" + why + ")");
    };
    if (bytes.size() < 10 || bytes.substr(0, 8) != kMagic) throw bad("no NPY 1.0 magic");
    const std::size_t len = static_cast<unsigned char>(bytes[8]) |
                            (static_cast<std::size_t>(static_cast<unsigned char>(bytes[9])) << 8);
    if (bytes.size() < 10 + len) throw bad("the header is cut short");
    const std::string_view dict = bytes.substr(10, len);
    NpyHeader h;
    h.header_bytes = 10 + len;
    const std::string_view descr_key = "{'descr': ",
                           shape_key = ", 'fortran_order': False, 'shape': (";
    if (dict.substr(0, descr_key.size()) != descr_key) throw bad("no 'descr' first");
    const std::size_t shape_at = dict.find(shape_key);
    if (shape_at == std::string_view::npos) throw bad("not a C-order 1-D array");
    h.descr = std::string(dict.substr(descr_key.size(), shape_at - descr_key.size()));
    const char* first = dict.data() + shape_at + shape_key.size();
    const auto [end, ec] = std::from_chars(first, dict.data() + dict.size(), h.records);
    const std::string_view rest(end, static_cast<std::size_t>(dict.data() + dict.size() - end));
    if (ec != std::errc{} || rest.substr(0, 4) != ",), ") throw bad("not a 1-D shape");
    return h;
}

}  // namespace phasespace::io

#pragma once
// Small text parsing shared by the command line and the scene files.

#include <charconv>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace phasespace {

/// Keeps a message on one line: control characters become \xNN.
inline std::string one_line(std::string_view text) {
    std::string out;
    for (const char ch : text) {
        const auto u = static_cast<unsigned char>(ch);
        if (u < 0x20 || u == 0x7f) {
            const char* hex = "0123456789abcdef";
            out += "\\x", out += hex[u >> 4], out += hex[u & 15];
        } else {
            out += ch;
        }
    }
    return out;
}

/// `text` without the characters of `chars` at either end.
inline std::string_view trim(std::string_view text, std::string_view chars = " \t") {
    const std::size_t first = text.find_first_not_of(chars);
    if (first == std::string_view::npos) return {};
    return text.substr(first, text.find_last_not_of(chars) - first + 1);
}

/// One UTF-8 sequence read at the start of `text` (not empty).
struct Utf8Char {
    char32_t code_point = 0;  ///< when valid
    std::size_t length = 1;   ///< bytes read: the whole sequence, or the invalid part of it
    bool valid = false;       ///< RFC 3629: no overlong forms, surrogates or past U+10FFFF
};

/// Decodes the sequence at the start of `text`. An invalid one reports the lead byte and the
/// continuation bytes that follow it (up to the length the lead announces) as its length.
inline Utf8Char decode_utf8_char(std::string_view text) {
    const auto* s = reinterpret_cast<const unsigned char*>(text.data());
    const unsigned char b = s[0];
    if (b < 0x80) return {b, 1, true};
    std::size_t length = 0;
    char32_t cp = 0, min = 0;
    if ((b & 0xE0) == 0xC0) {
        length = 2, cp = b & 0x1F, min = 0x80;
    } else if ((b & 0xF0) == 0xE0) {
        length = 3, cp = b & 0x0F, min = 0x800;
    } else if ((b & 0xF8) == 0xF0) {
        length = 4, cp = b & 0x07, min = 0x10000;
    } else {
        return {0, 1, false};
    }
    std::size_t k = 1;
    for (; k < length && k < text.size() && (s[k] & 0xC0) == 0x80; ++k) {
        cp = (cp << 6) | (s[k] & 0x3F);
    }
    const bool valid =
        k == length && cp >= min && cp <= 0x10FFFF && !(cp >= 0xD800 && cp <= 0xDFFF);
    return {valid ? cp : 0, k, valid};
}

/// The pieces of `text` between `sep` characters (empty pieces kept; "" gives one piece).
inline std::vector<std::string_view> split(std::string_view text, char sep) {
    std::vector<std::string_view> parts;
    std::size_t start = 0;
    while (true) {
        const std::size_t end = text.find(sep, start);
        parts.push_back(text.substr(start, end - start));
        if (end == std::string_view::npos) return parts;
        start = end + 1;
    }
}

/// Bytes from "2147483648", "512M", "2G", "1.5GiB", ... (K/M/G/T are powers of 1024);
/// nullopt when it is not a positive size of at most 1e18 bytes.
inline std::optional<std::size_t> parse_byte_size(std::string_view text) {
    double x = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
    const std::string_view unit(end, static_cast<std::size_t>(text.data() + text.size() - end));
    double scale = 0;
    if (unit.empty() || unit == "B") scale = 1;
    if (unit == "K" || unit == "KiB") scale = 1024.0;
    if (unit == "M" || unit == "MiB") scale = 1024.0 * 1024;
    if (unit == "G" || unit == "GiB") scale = 1024.0 * 1024 * 1024;
    if (unit == "T" || unit == "TiB") scale = 1024.0 * 1024 * 1024 * 1024;
    if (ec != std::errc() || scale == 0 || !std::isfinite(x) || x * scale < 1 || x * scale > 1e18) {
        return std::nullopt;
    }
    return static_cast<std::size_t>(x * scale);
}

}  // namespace phasespace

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

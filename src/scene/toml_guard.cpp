#include "scene/toml_guard.h"

#include <cstdint>

namespace phasespace::scene {
namespace {

bool is_ascii(char ch) { return static_cast<unsigned char>(ch) < 0x80; }

/// "U+00DF" for the UTF-8 sequence at `at`, or "byte 0xNN" when it is not valid UTF-8.
std::string character_name(std::string_view text, std::size_t at) {
    const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
    const unsigned char lead = byte(at);
    const int extra = lead >= 0xf0 && lead < 0xf5 ? 3 : lead >= 0xe0 ? 2 : lead >= 0xc2 ? 1 : -1;
    const char* hex = "0123456789ABCDEF";
    std::uint32_t cp = extra == 3 ? lead & 0x07u : extra == 2 ? lead & 0x0fu : lead & 0x1fu;
    bool valid = extra > 0 && text.size() - at > static_cast<std::size_t>(extra);
    for (int i = 1; valid && i <= extra; ++i) {
        const unsigned char c = byte(at + static_cast<std::size_t>(i));
        valid = (c & 0xc0) == 0x80;
        cp = (cp << 6) | (c & 0x3fu);
    }
    if (!valid) return std::string("byte 0x") + hex[lead >> 4] + hex[lead & 15];
    std::string digits;
    for (int shift = cp > 0xffff ? 20 : 12; shift >= 0; shift -= 4)
        digits += hex[(cp >> shift) & 15];
    return "U+" + digits;
}

TomlHazard hazard_at(std::string_view text, std::size_t at, const std::string& where) {
    TomlHazard h;
    for (std::size_t i = 0; i < at; ++i) {
        if (text[i] == '\n') {
            ++h.line, h.column = 1;
        } else if ((static_cast<unsigned char>(text[i]) & 0xc0) != 0x80) {
            ++h.column;
        }
    }
    h.what = "unexpected character " + character_name(text, at) + " " + where;
    return h;
}

}  // namespace

std::optional<TomlHazard> find_toml_hazard(std::string_view text) {
    const std::size_t n = text.size();
    const auto at = [&](std::size_t i, char ch) { return i < n && text[i] == ch; };
    const auto triple = [&](std::size_t i, char q) {
        return at(i, q) && at(i + 1, q) && at(i + 2, q);
    };
    std::size_t i = 0;
    while (i < n) {
        const char ch = text[i];
        if (ch == '#') {
            while (i < n && text[i] != '\n') ++i;
        } else if ((ch == '"' || ch == '\'') && triple(i, ch)) {
            // multi-line string: up to two more quotes before the closing three are content
            i += 3;
            while (i < n && !triple(i, ch)) {
                if (ch == '"' && text[i] == '\\') {
                    ++i;
                    std::size_t j = i;
                    while (j < n && (text[j] == ' ' || text[j] == '\t')) ++j;
                    if (j < n && (text[j] == '\n' || text[j] == '\r')) {
                        while (j < n && (text[j] == ' ' || text[j] == '\t' || text[j] == '\n' ||
                                         text[j] == '\r')) {
                            ++j;
                        }
                        if (j < n && !is_ascii(text[j])) {
                            return hazard_at(text, j, "after a line-ending backslash");
                        }
                    } else if (i < n && !is_ascii(text[i])) {
                        return hazard_at(text, i, "after a backslash (not an escape sequence)");
                    }
                }
                ++i;
            }
            i += 3;
            for (int k = 0; k < 2 && at(i, ch); ++k) ++i;
        } else if (ch == '"' || ch == '\'') {
            ++i;
            while (i < n && text[i] != ch && text[i] != '\n') {
                i += ch == '"' && text[i] == '\\' && !at(i + 1, '\n') ? 2 : 1;
            }
            ++i;
        } else if (!is_ascii(ch)) {
            return hazard_at(text, i, "outside a string or comment (TOML allows only ASCII there)");
        } else {
            ++i;
        }
    }
    return std::nullopt;
}

}  // namespace phasespace::scene

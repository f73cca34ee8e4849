#include "toml/guard.h"
#include "core/text.h"

#include <cstdint>
#include <string>

namespace phasespace::tomlio {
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

/// The length of the valid UTF-8 prefix of `text`.
std::size_t valid_utf8_prefix(std::string_view text) {
    std::size_t i = 0;
    while (i < text.size()) {
        const Utf8Char c = decode_utf8_char(text.substr(i));
        if (!c.valid) return i;
        i += c.length;
    }
    return i;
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
    // toml++ decodes UTF-8 before it classifies anything and stops at the first invalid
    // sequence with its own message; what follows that is never classified
    const std::size_t n = valid_utf8_prefix(text);
    const auto at = [&](std::size_t i, char ch) { return i < n && text[i] == ch; };
    const auto triple = [&](std::size_t i, char q) {
        return at(i, q) && at(i + 1, q) && at(i + 2, q);
    };
    // A quote opens a string only where TOML can have one: at the start of a line (after
    // spaces) or after '=', '[', ',', '{' or '.'. Elsewhere (as in `dt = 0.5"...`) the text is
    // malformed, and toml++ scans a bare value on through the quote, classifying what follows.
    const auto opens_string = [](char before) {
        return before == '\n' || before == '=' || before == '[' || before == ',' || before == '{' ||
               before == '.';
    };
    char before = '\n';  // the last character outside strings on this line that is not a blank
    // Where a value starts: after '=', and after '[' or ',' inside an array. There a character
    // that opens neither a string, an array nor an inline table starts a bare value (a number,
    // a boolean, a date), which toml++ scans up to a delimiter, through any quote: in
    // `x = 1<~="...` the quote opens no string. Arrays and inline tables nest ('[' or '{').
    std::string nesting;
    const auto value_starts = [&] {
        return before == '=' ||
               ((before == '[' || before == ',') && !nesting.empty() && nesting.back() == '[');
    };
    const auto ends_bare = [](char c) {
        return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == ',' || c == ']' ||
               c == '}' || c == '#';
    };
    std::size_t i = 0;
    while (i < n) {
        const char ch = text[i];
        if (value_starts() && ch != '"' && ch != '\'' && ch != '[' && ch != '{' && !ends_bare(ch)) {
            for (; i < n && !ends_bare(text[i]); ++i) {
                if (!is_ascii(text[i])) {
                    return hazard_at(text, i,
                                     "outside a string or comment (TOML allows only ASCII there)");
                }
            }
            before = 'v';  // a value ended: what follows on the line is no value start
            continue;
        }
        if (ch == '[' || ch == '{') {
            // an array or inline table in a value; '[' elsewhere starts a table header
            nesting += value_starts() || ch == '{' ? ch : 'h';
        } else if ((ch == ']' || ch == '}') && !nesting.empty()) {
            nesting.pop_back();
        }
        if ((ch == '"' || ch == '\'') && !opens_string(before)) {
            before = ch;
            ++i;
        } else if (ch == '#') {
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
                    } else if (j < n && !is_ascii(text[j])) {
                        // toml++ skips the blanks after a backslash (a line-ending backslash
                        // may have some) before it looks for the line end
                        return hazard_at(text, j, "after a backslash (not an escape sequence)");
                    }
                }
                ++i;
            }
            i += 3;
            for (int k = 0; k < 2 && at(i, ch); ++k) ++i;
            before = ch;
        } else if (ch == '"' || ch == '\'') {
            ++i;
            while (i < n && text[i] != ch && text[i] != '\n') {
                i += ch == '"' && text[i] == '\\' && !at(i + 1, '\n') ? 2 : 1;
            }
            ++i;
            before = ch;
        } else if (!is_ascii(ch)) {
            return hazard_at(text, i, "outside a string or comment (TOML allows only ASCII there)");
        } else {
            if (ch == '\n') {
                before = '\n';
            } else if (ch != ' ' && ch != '\t' && ch != '\r') {
                before = ch;
            }
            ++i;
        }
    }
    return std::nullopt;
}

}  // namespace phasespace::tomlio

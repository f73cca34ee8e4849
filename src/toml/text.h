#pragma once
// TOML literals for writing scene files and override values.

#include <string>
#include <string_view>

#include "core/format.h"

namespace phasespace::tomlio {

/// A TOML basic string: quotes, backslashes and control characters escaped.
inline std::string toml_string(std::string_view s) {
    std::string out = "\"";
    for (const char ch : s) {
        const auto u = static_cast<unsigned char>(ch);
        if (ch == '"' || ch == '\\') {
            out += '\\', out += ch;
        } else if (ch == '\n') {
            out += "\\n";
        } else if (ch == '\t') {
            out += "\\t";
        } else if (u < 0x20 || u == 0x7f) {
            const char* hex = "0123456789ABCDEF";
            out += "\\u00", out += hex[u >> 4], out += hex[u & 15];
        } else {
            out += ch;
        }
    }
    return out + "\"";
}

/// A finite double as TOML that reads back to the same double (the shortest such text).
inline std::string toml_number(double x) { return format_number(x); }

}  // namespace phasespace::tomlio

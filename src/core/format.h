#pragma once
// Number formatting shared by messages and CSV: the shortest text that reads back to the same
// double (at most 17 significant digits), "inf", "-inf" and "nan" for non-finite values.

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

namespace phasespace {

/// Writes `x` into `out` (at least 32 chars); returns the end.
inline char* format_number(char* out, double x) {
    if (std::isnan(x)) {
        out[0] = 'n', out[1] = 'a', out[2] = 'n';
        return out + 3;
    }
    return std::to_chars(out, out + 32, x).ptr;
}

inline std::string format_number(double x) {
    char buf[32];
    return std::string(buf, format_number(buf, x));
}

/// A count held in a double, as an integer when it is one (no exponent).
inline std::string format_count(double n) {
    if (n >= 0 && n < 9e18 && n == std::floor(n)) {
        return std::to_string(static_cast<unsigned long long>(n));
    }
    return format_number(n);
}

/// A byte count for messages, e.g. "1.5 GiB".
inline std::string format_bytes(double bytes) {
    const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    int u = 0;
    while (bytes >= 1024 && u < 6) bytes /= 1024, ++u;
    char buf[64];
    const int n = std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.3g %s", bytes, units[u]);
    return std::string(buf, static_cast<std::size_t>(n));
}

}  // namespace phasespace

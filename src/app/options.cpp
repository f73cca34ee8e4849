#include "app/options.h"

#include <charconv>
#include <cmath>
#include <string>

#include "core/error.h"

namespace phasespace::app {

std::size_t parse_byte_size(std::string_view text, std::string_view flag) {
    double x = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
    std::string_view unit(end, static_cast<std::size_t>(text.data() + text.size() - end));
    double scale = 0;
    if (unit.empty() || unit == "B")
        scale = 1;
    else if (unit == "K" || unit == "KiB")
        scale = 1024.0;
    else if (unit == "M" || unit == "MiB")
        scale = 1024.0 * 1024;
    else if (unit == "G" || unit == "GiB")
        scale = 1024.0 * 1024 * 1024;
    else if (unit == "T" || unit == "TiB")
        scale = 1024.0 * 1024 * 1024 * 1024;
    if (ec != std::errc() || scale == 0 || !std::isfinite(x) || x <= 0 || x * scale > 1e18) {
        throw InvalidInput(std::string(flag) + " '" + std::string(text) +
                           "': expected a positive size such as 512M or 2G");
    }
    return static_cast<std::size_t>(x * scale);
}

}  // namespace phasespace::app

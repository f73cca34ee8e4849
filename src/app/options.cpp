#include "app/options.h"

#include <string>

#include "core/error.h"
#include "core/text.h"

namespace phasespace::app {

std::size_t parse_byte_size(std::string_view text, std::string_view flag) {
    const std::optional<std::size_t> bytes = phasespace::parse_byte_size(text);
    if (!bytes) {
        throw InvalidInput(std::string(flag) + " '" + std::string(text) +
                           "': expected a positive size such as 512M or 2G");
    }
    return *bytes;
}

}  // namespace phasespace::app

#pragma once
// Parsing helpers shared by the subcommands.

#include <cstddef>
#include <string_view>

namespace phasespace::app {

/// Parses "2147483648", "512M", "2G", "1.5GiB"... into bytes; throws InvalidInput naming `flag`.
std::size_t parse_byte_size(std::string_view text, std::string_view flag);

}  // namespace phasespace::app

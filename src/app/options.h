#pragma once
// Parsing helpers shared by the subcommands.

#include <cstddef>
#include <initializer_list>
#include <string>
#include <string_view>

namespace CLI {
class App;
}

namespace phasespace::app {

/// The checks every option of `app` and its subcommands gets (call after adding them all): an
/// empty value ("-o ''", "--frames ''") and an integer that does not fit 64 bits are usage
/// errors naming the option, whatever the command.
void refuse_meaningless_values(CLI::App& app);

/// Checks an output path a command was given (-o, --diff, --report...) before any work: a
/// stream (stdout, a device, a FIFO) is taken as it is; a path ending in '/', without an
/// extension or naming an existing folder is a folder (when `folder_ok`); otherwise its
/// extension must be one of `extensions` (".png"). Throws InvalidInput naming `flag`.
void check_output_extension(const std::string& path,
                            std::initializer_list<std::string_view> extensions, bool folder_ok,
                            std::string_view flag, std::string_view command);

/// Whether `path` is to be a folder by the rules of check_output_extension.
bool names_a_folder(const std::string& path);

/// Parses "2147483648", "512M", "2G", "1.5GiB"... into bytes; throws InvalidInput naming `flag`.
std::size_t parse_byte_size(std::string_view text, std::string_view flag);

}  // namespace phasespace::app

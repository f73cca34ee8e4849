#include "app/options.h"

#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <string>

#include "core/error.h"
#include "core/text.h"
#include "io/atomic_file.h"

namespace phasespace::app {

void refuse_meaningless_values(CLI::App& app) {
    for (CLI::Option* opt : app.get_options()) {
        if (opt->get_type_size_max() == 0) continue;  // a flag without a value
        const CLI::Validator non_empty(
            [](std::string& value) {
                return value.empty() ? std::string("an empty value means nothing here")
                                     : std::string();
            },
            "", "non-empty");
        opt->check(non_empty);
        const std::string type = opt->get_type_name();
        if (type.starts_with("INT") || type.starts_with("UINT")) {
            const CLI::Validator fits(
                [](std::string& value) {
                    std::int64_t x = 0;
                    const char* end = value.data() + value.size();
                    const char* begin = value.data() + (value.starts_with('+') ? 1 : 0);
                    const auto [ptr, ec] = std::from_chars(begin, end, x);
                    if (ec == std::errc::result_out_of_range) {
                        return "'" + value.substr(0, 40) + "' does not fit a 64-bit integer";
                    }
                    return std::string();
                },
                "", "fits-64-bits");
            opt->check(fits);
        }
    }
    for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
        refuse_meaningless_values(*sub);
    }
}

bool names_a_folder(const std::string& path) {
    std::error_code ec;
    return path.ends_with('/') || std::filesystem::path(path).extension().empty() ||
           std::filesystem::is_directory(path, ec);
}

void check_output_extension(const std::string& path,
                            std::initializer_list<std::string_view> extensions, bool folder_ok,
                            std::string_view flag, std::string_view command) {
    if (path.empty()) throw InvalidInput(std::string(flag) + " '': an empty path");
    if (io::is_stream_output(path)) return;
    if (folder_ok && names_a_folder(path)) return;
    const std::string ext = std::filesystem::path(path).extension().string();
    // a command that writes one file takes a name without an extension as it is (an existing
    // folder of that name is its write error)
    if (!folder_ok && ext.empty()) return;
    for (const std::string_view e : extensions) {
        if (ext == e) return;
    }
    std::string known;
    for (const std::string_view e : extensions) {
        known += known.empty() ? "" : ", ";
        known += e;
    }
    std::string message = std::string(flag) + " '" + one_line(path) + "': ";
    if (ext.empty()) {
        message += "no file extension";
    } else {
        message += '\'';
        message += one_line(ext);
        message += "' files";
    }
    message += " cannot be written by " + std::string(command) + " (it writes " + known;
    message += folder_ok ? std::string("; end a folder's name with /)") : std::string(")");
    throw InvalidInput(message);
}

std::size_t parse_byte_size(std::string_view text, std::string_view flag) {
    const std::optional<std::size_t> bytes = phasespace::parse_byte_size(text);
    if (!bytes) {
        throw InvalidInput(std::string(flag) + " '" + std::string(text) +
                           "': expected a positive size such as 512M or 2G");
    }
    return *bytes;
}

}  // namespace phasespace::app

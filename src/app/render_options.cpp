#include "app/render_options.h"

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace phasespace::app {

void add_backend_option(CLI::App& command, render::Backend& backend) {
    std::vector<std::string> names;
    std::string list;
    for (const auto& entry : render::backend_names) {
        names.emplace_back(entry.name);
        list += list.empty() ? "" : "|";
        list += entry.name;
    }
    command
        .add_option_function<std::string>(
            "--backend",
            [&backend](const std::string& name) { backend = render::parse_backend(name); },
            "GL context backend: auto (OSMesa if built, else EGL), osmesa or egl")
        ->check(CLI::IsMember(names))
        ->type_name(list)
        ->default_str("auto");
}

void add_samples_option(CLI::App& command, int& samples) {
    command.add_option("--samples", samples, "samples per pixel: 1, or 4 for 4x MSAA")
        ->check(CLI::IsMember({1, 4}))
        ->default_str("1");
}

}  // namespace phasespace::app

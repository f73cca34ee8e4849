#pragma once
// app/: the `phasespace` executable: main.cpp and one thin file per subcommand (its options ->
// calls into the libraries below -> an exit code from the one table in core/error.h). It may
// use every layer; nothing uses it. Each subcommand adds itself to the CLI11 app (add_command); its
// callback runs the command and stores the exit code in `status`. Errors are thrown (core/error.h).

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <utility>

namespace phasespace::app {

/// Adds the subcommand `name` to `app` with one `Options` shared by its flags and its run: the
/// caller binds the flags to the returned options; the callback stores run(options)'s exit
/// code in `status`.
template <class Options>
std::pair<CLI::App*, std::shared_ptr<Options>> add_command(CLI::App& app, int& status,
                                                           int (*run)(const Options&),
                                                           std::string name,
                                                           std::string description) {
    auto options = std::make_shared<Options>();
    CLI::App* command = app.add_subcommand(std::move(name), std::move(description));
    command->callback([options, run, &status] { status = run(*options); });
    return {command, options};
}

void add_simulate_command(CLI::App& app, int& status);
void add_merge_command(CLI::App& app, int& status);
void add_schemes_command(CLI::App& app, int& status);
void add_demo_command(CLI::App& app, int& status);
void add_render_command(CLI::App& app, int& status);
void add_animate_command(CLI::App& app, int& status);
void add_info_command(CLI::App& app, int& status);
void add_compare_command(CLI::App& app, int& status);
void add_golden_command(CLI::App& app, int& status);
void add_interactive_command(CLI::App& app, int& status);
void add_serve_command(CLI::App& app, int& status);

}  // namespace phasespace::app

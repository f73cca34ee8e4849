#pragma once
// app/: the `phasespace` executable: main.cpp and one thin file per subcommand (its options ->
// calls into the libraries below -> an exit code from the one table in core/error.h). It may
// use every layer; nothing uses it. Each subcommand adds itself to the CLI11 app; its callback
// runs the command and stores the exit code in `status`. Errors are thrown (core/error.h).

namespace CLI {
class App;
}

namespace phasespace::app {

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

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "app/commands.h"
#include "core/error.h"
#include "core/malloc_tuning.h"

int main(int argc, char** argv) {
    using namespace phasespace;
    tune_malloc();
    CLI::App cli{
        "phasespace: steps 1D mass-spring systems under time integrators and renders "
        "their phase-space orbits offscreen.",
        "phasespace"};
    cli.set_version_flag("--version", "phasespace " PHASESPACE_VERSION);
    cli.require_subcommand(1);
    int status = exit_code::ok;
    app::add_simulate_command(cli, status);
    app::add_schemes_command(cli, status);
    app::add_render_command(cli, status);
    app::add_animate_command(cli, status);
    app::add_demo_command(cli, status);
    app::add_info_command(cli, status);
    app::add_compare_command(cli, status);
    app::add_golden_command(cli, status);
    app::add_interactive_command(cli, status);
    try {
        cli.parse(argc, argv);
    } catch (const CLI::Success& e) {
        return cli.exit(e);  // --help, --help-all, --version
    } catch (const CLI::ParseError& e) {
        std::cerr << "phasespace: " << e.what() << " (see --help)\n";
        return exit_code::usage;
    } catch (const Error& e) {
        std::cerr << "phasespace: error: " << e.what() << "\n";
        return e.exit_code();
    } catch (const std::exception& e) {
        std::cerr << "phasespace: error: " << e.what() << "\n";
        return exit_code::failure;
    }
    return status;
}

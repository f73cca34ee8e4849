#include <CLI/CLI.hpp>
#include <algorithm>
#include <exception>
#include <iostream>
#include <new>
#include <string>

#include "app/commands.h"
#include "core/error.h"
#include "core/malloc_tuning.h"

namespace {

/// `text` on one line: line breaks become spaces.
std::string one_line(std::string text) {
    std::replace_if(
        text.begin(), text.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
    return text;
}

}  // namespace

int main(int argc, char** argv) {
    using namespace phasespace;
    tune_malloc();
    CLI::App cli{
        "phasespace: steps 1D mass-spring systems under time integrators and renders "
        "their phase-space orbits offscreen.",
        "phasespace"};
    cli.set_version_flag("--version", "phasespace " PHASESPACE_VERSION);
    cli.require_subcommand(1);
    cli.footer(
        "Exit codes, the same for every command: 0 success (compare: the images match; golden "
        "run: every case passed), 1 compare: the images differ, golden run: a case failed, 2 bad "
        "usage or an invalid value (flag, scene, manifest), 3 an input that cannot be read, 4 an "
        "output that cannot be written, 5 the environment failed (GL set-up, shaders, ffmpeg, a "
        "child process), 6 compare: the image sizes differ, 128+N stopped by signal N (130 "
        "SIGINT, 143 SIGTERM).");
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
    } catch (const std::bad_alloc&) {
        std::cerr << "phasespace: error: out of memory\n";
        return exit_code::failure;
    } catch (const std::exception& e) {
        // an exception no layer turned into an Error: still one line and the environment's code
        std::cerr << "phasespace: error: " << one_line(e.what()) << "\n";
        return exit_code::failure;
    } catch (...) {
        std::cerr << "phasespace: error: unexpected exception\n";
        return exit_code::failure;
    }
    return status;
}

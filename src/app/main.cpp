#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <exception>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/options.h"
#include "core/error.h"
#include "core/malloc_tuning.h"
#include "core/streams.h"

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
    // before anything opens a file: closed fds 0-2 onto /dev/null, SIGPIPE and SIGXFSZ ignored
    // (a failed write is then an error with its errno, exit code 4, not a kill)
    core::prepare_standard_streams();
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
    app::refuse_meaningless_values(cli);
    // "phasespace rendr": name the unknown command (CLI11 would only say "not expected")
    const std::vector<CLI::App*> commands = cli.get_subcommands([](CLI::App*) { return true; });
    const bool known = argc > 1 && std::any_of(commands.begin(), commands.end(), [&](CLI::App* c) {
                           return c->get_name() == argv[1];
                       });
    if (argc > 1 && argv[1][0] != '-' && !known) {
        std::string names;
        for (const CLI::App* sub : commands) {
            names += names.empty() ? "" : ", ";
            names += sub->get_name();
        }
        std::string shown = one_line(argv[1]);
        if (shown.size() > 64) shown = shown.substr(0, 64) + "...";
        std::cerr << "phasespace: unknown command '" << shown << "' (commands: " << names
                  << "; see --help)\n";
        return exit_code::usage;
    }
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
    // what went to stdout (a path, a report) must have arrived: a closed pipe is an error
    errno = 0;
    if (!(std::cout << std::flush)) {
        const int err = errno;
        std::cerr << "phasespace: error: cannot write '-' (standard output): "
                  << (err != 0 ? std::strerror(err) : "write failed") << "\n";
        return exit_code::unwritable;
    }
    return status;
}

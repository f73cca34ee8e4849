#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <new>
#include <streambuf>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/options.h"
#include "app/server_binary.h"
#include "core/bounded_read.h"
#include "core/error.h"
#include "core/malloc_tuning.h"
#include "core/message.h"
#include "core/streams.h"

namespace {

/// std::cout's buffer: writes to fd 1 and keeps the errno of the first failed write, so that
/// a closed pipe or a full device on stdout is reported with its reason at exit (and a stdout
/// that was closed at start fails with EBADF, as it would have without the /dev/null onto it).
class StdoutBuffer : public std::streambuf {
  public:
    StdoutBuffer() { setp(buffer_, buffer_ + sizeof buffer_); }
    int error() const { return error_; }

  protected:
    int_type overflow(int_type ch) override {
        if (!drain()) return traits_type::eof();
        if (!traits_type::eq_int_type(ch, traits_type::eof())) {
            *pptr() = traits_type::to_char_type(ch);
            pbump(1);
        }
        return traits_type::not_eof(ch);
    }
    int sync() override { return drain() ? 0 : -1; }

  private:
    bool drain() {
        const char* p = pbase();
        const char* end = pptr();
        setp(buffer_, buffer_ + sizeof buffer_);
        if (error_ != 0) return false;
        if (p != end && phasespace::core::stdout_was_closed()) error_ = EBADF;
        while (p < end && error_ == 0) {
            const ssize_t n = ::write(STDOUT_FILENO, p, static_cast<std::size_t>(end - p));
            if (n < 0 && errno == EINTR) continue;
            if (n < 0) error_ = errno;
            if (n > 0) p += n;
        }
        return error_ == 0;
    }

    char buffer_[1 << 14];
    int error_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
    using namespace phasespace;
#if !PHASESPACE_WITH_SERVER
    // serve and golden review: the process becomes phasespace-serve, as it was started
    if (app::runs_in_server_binary(argc, argv)) return app::exec_server_binary(argv);
#endif
    // before anything opens a file: closed fds 0-2 onto /dev/null, SIGPIPE and SIGXFSZ ignored
    // (a failed write is then an error with its errno, exit code 4, not a kill)
    core::prepare_standard_streams();
    // the process is one run: every input read is remembered so no output replaces it
    const RunScope run;
    // never destroyed: std::cout is flushed after main returns, through this buffer
    auto* stdout_buffer = new StdoutBuffer;
    std::cout.rdbuf(stdout_buffer);
    tune_malloc();
    CLI::App cli{
        "phasespace: steps 1D mass-spring systems under time integrators and renders "
        "their phase-space orbits offscreen.",
        "phasespace"};
    cli.set_version_flag("--version", "phasespace " PHASESPACE_VERSION);
    cli.require_subcommand(1);
    cli.footer(
        "Exit codes, the same for every command: 0 success (compare: the images match; golden "
        "run: every case passed), 1 compare: the images differ, golden run: a case failed, a "
        "run-time numerical failure (Newton's method under a general force law), 2 bad "
        "usage or an invalid value (flag, scene, manifest), 3 an input that cannot be read, 4 an "
        "output that cannot be written, 5 the environment failed (GL set-up, shaders, ffmpeg, a "
        "child process), 6 compare: the image sizes differ, 128+N stopped by signal N (130 "
        "SIGINT, 143 SIGTERM).");
    int status = exit_code::ok;
    app::add_simulate_command(cli, status);
    app::add_merge_command(cli, status);
    app::add_schemes_command(cli, status);
    app::add_render_command(cli, status);
    app::add_animate_command(cli, status);
    app::add_demo_command(cli, status);
    app::add_info_command(cli, status);
    app::add_compare_command(cli, status);
    app::add_golden_command(cli, status);
    app::add_interactive_command(cli, status);
    app::add_serve_command(cli, status);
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
        std::string shown = core::bounded_line(argv[1]);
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
        std::cerr << "phasespace: " << core::bounded_line(e.what()) << " (see --help)\n";
        return exit_code::usage;
    } catch (const Error& e) {
        std::cerr << "phasespace: error: " << core::bounded_line(e.what()) << "\n";
        return e.exit_code();
    } catch (const std::bad_alloc&) {
        const std::string asked = core::named_request();
        std::cerr << "phasespace: error: out of memory"
                  << (asked.empty() ? "" : " for " + core::bounded_line(asked)) << "\n";
        return exit_code::failure;
    } catch (const std::exception& e) {
        // an exception no layer turned into an Error: still one line and the environment's code
        std::cerr << "phasespace: error: " << core::bounded_line(e.what()) << "\n";
        return exit_code::failure;
    } catch (...) {
        std::cerr << "phasespace: error: unexpected exception\n";
        return exit_code::failure;
    }
    // what went to stdout (a path, a report) must have arrived: a closed pipe is an error
    // (and what went through C's stdio: printf tables)
    std::cout.flush();
    int error = stdout_buffer->error();
    errno = 0;
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
        if (error == 0) error = errno != 0 ? errno : EIO;
    }
    if (error != 0) {
        std::cerr << "phasespace: error: cannot write '-' (standard output): "
                  << std::strerror(error) << "\n";
        return exit_code::unwritable;
    }
    return status;
}

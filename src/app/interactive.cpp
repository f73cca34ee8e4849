// `phasespace interactive [SCENE]`: a Session driven by one command per line on stdin, with
// GNU readline (history, completion) at a terminal and plain lines from a pipe; --json for
// programs.
#include <readline/history.h>
#include <readline/readline.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "app/commands.h"
#include "app/options.h"
#include "app/render_options.h"
#include "core/bounded_read.h"
#include "core/error.h"
#include "core/message.h"
#include "core/stop.h"
#include "embedded/scenes.h"
#include "io/atomic_file.h"
#include "session/session.h"
#include "session/session_commands.h"
#include "sim/registry.h"

namespace phasespace::app {
namespace {

constexpr const char* kDefaultScene = "five-schemes.toml";

struct InteractiveOptions {
    std::optional<std::string> scene;
    std::string preview = "output/preview.png";
    bool no_preview = false;
    bool json = false;
    std::vector<std::string> sets, budgets;
    FigureFlags figure;
    AssetFlags assets;
    render::Backend backend = render::Backend::auto_;
};

/// SIGINT and SIGTERM for the whole session; readline's key reader reaches it here.
core::StopSignals* g_stop = nullptr;

/// Readline's callbacks are plain C functions: they reach the session through this pointer,
/// set only while the terminal loop runs.
session::Session* g_session = nullptr;
std::vector<std::string> g_candidates;
std::size_t g_next_candidate = 0;

char* next_candidate(const char* text, int state) {
    if (state == 0) g_next_candidate = 0;
    const std::string_view prefix(text);
    while (g_next_candidate < g_candidates.size()) {
        const std::string& c = g_candidates[g_next_candidate++];
        if (c.starts_with(prefix)) return ::strdup(c.c_str());
    }
    return nullptr;
}

/// Completes command names, then set's keys, scheme names and help topics; paths otherwise.
char** complete(const char* text, int start, int /*end*/) {
    const std::string before(rl_line_buffer, static_cast<std::size_t>(start));
    std::istringstream words(before);
    std::vector<std::string> args;
    for (std::string w; words >> w;) args.push_back(w);
    g_candidates.clear();
    if (args.empty()) {
        g_candidates = session::command_names();
    } else if (args[0] == "set" && args.size() == 1 && g_session) {
        g_candidates = g_session->keys();
    } else if (args[0] == "scheme") {
        g_candidates = {"lecture", "all"};
        for (const sim::SchemePtr& s : sim::builtin_schemes()) {
            g_candidates.push_back(s->info().name);
        }
    } else if (args[0] == "help" && args.size() == 1) {
        g_candidates = session::command_names();
    } else if (args[0] == "render" || args[0] == "animate" || args[0] == "save") {
        return nullptr;  // file names
    }
    rl_attempted_completion_over = 1;
    if (g_candidates.empty()) return nullptr;
    return rl_completion_matches(text, next_candidate);
}

/// Reads a key for readline; a SIGINT at the prompt clears the line (a fresh prompt), a
/// SIGTERM ends the input.
int read_key(FILE* stream) {
    while (true) {
        unsigned char ch = 0;
        const ssize_t n = ::read(::fileno(stream), &ch, 1);
        if (n == 1) return ch;
        if (n == 0 || errno != EINTR) return EOF;
        if (g_stop->signal() == SIGINT) {
            g_stop->clear();
            rl_replace_line("", 0);
            std::fputs("^C", rl_outstream);
            rl_crlf();
            rl_on_new_line();
            rl_redisplay();
        } else if (g_stop->signal() != 0) {
            rl_replace_line("", 0);
            return EOF;
        }
    }
}

std::string history_file() {
    const char* home = std::getenv("HOME");
    return home && *home ? std::string(home) + "/.phasespace_history" : std::string();
}

/// One line of input; false at the end of input (or a signal in piped mode).
class LineReader {
  public:
    explicit LineReader(bool terminal) : terminal_(terminal) {
        if (!terminal_) return;
        rl_readline_name = "phasespace";
        rl_catch_signals = 0;
        rl_getc_function = read_key;
        rl_attempted_completion_function = complete;
        rl_completer_word_break_characters = const_cast<char*>(" \t\n\"'=,");
        rl_outstream = ::isatty(STDOUT_FILENO) ? stdout : stderr;
        using_history();
        history_ = history_file();
        if (!history_.empty()) read_history(history_.c_str());
    }
    ~LineReader() {
        if (!terminal_ || history_.empty()) return;
        if (write_history(history_.c_str()) == 0) history_truncate_file(history_.c_str(), 1000);
    }
    LineReader(const LineReader&) = delete;
    LineReader& operator=(const LineReader&) = delete;

    bool next(std::string& line) {
        if (!terminal_) {
            // a signal interrupts the read (no SA_RESTART): the session ends after it
            return static_cast<bool>(std::getline(std::cin, line)) && g_stop->signal() == 0;
        }
        char* text = readline("phasespace> ");
        if (!text) return false;
        line = text;
        std::free(text);
        const HIST_ENTRY* last =
            history_length > 0 ? history_get(history_base + history_length - 1) : nullptr;
        if (line.find_first_not_of(" \t") != std::string::npos && !(last && line == last->line)) {
            add_history(line.c_str());
        }
        return true;
    }

  private:
    bool terminal_;
    std::string history_;
};

std::string scene_text(const InteractiveOptions& o, std::filesystem::path& source) {
    if (!o.scene) {
        const auto bytes = embedded::scenes(kDefaultScene);
        if (bytes.empty()) throw Error(std::string("scene ") + kDefaultScene + " is not embedded");
        source = std::filesystem::path("assets/scenes") / kDefaultScene;
        return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    }
    source = *o.scene;
    return read_bounded(source, InputKind::scene);
}

int run_interactive(const InteractiveOptions& o) {
    const std::vector<FlagOverride> flags = flag_overrides(o.figure);
    std::vector<std::string> sets = o.sets;
    append_budget_overrides(o.budgets, sets);
    for (const FlagOverride& f : flags) sets.push_back(f.set);
    const bool terminal = !o.json && ::isatty(STDIN_FILENO);

    // SIGINT and SIGTERM stop an animation after its frame, interrupt the prompt, and end a
    // piped session after the command in progress (exit 130, 143).
    // no SA_RESTART: a read waiting for input returns; a second Ctrl-C at a terminal clears
    // the line again instead of ending the process
    core::StopSignals stop({.restart = false, .second_signal_ends = false});
    g_stop = &stop;

    session::keep_freed_memory();
    session::SessionOptions so;
    so.preview = o.no_preview ? std::filesystem::path() : std::filesystem::path(o.preview);
    so.overrides = sets;
    so.backend = o.backend;
    so.render = render_overrides(o.assets);
    so.progress = ::isatty(STDERR_FILENO) != 0;
    so.stop = stop.token();
    std::filesystem::path source;
    std::string text = scene_text(o, source);
    if (!so.preview.empty()) {
        check_output_extension(o.preview, {".png"}, false, "--preview", "interactive");
        io::claim_output(so.preview, "--preview");  // never the scene it edits
    }
    const auto open_session = [&] {
        try {
            return session::Session(std::move(text), source, so);
        } catch (const InvalidInput& e) {
            throw InvalidInput(name_flags(e.what(), flags));
        }
    };
    session::Session session = open_session();
    g_session = &session;
    struct Forget {
        ~Forget() { g_session = nullptr; }
    } forget;

    if (terminal) {
        std::cerr << "phasespace interactive: " << source.string();
        if (!so.preview.empty()) std::cerr << ", preview " << so.preview.string();
        std::cerr << " (help lists the commands, Ctrl-D ends)\n";
    }
    LineReader reader(terminal);
    std::string line;
    while (reader.next(line)) {
        session::Reply reply;
        if (o.json) {
            if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
            try {
                reply = session::execute(session, session::parse_json_command(line));
            } catch (const Error& e) {
                reply.ok = false;
                reply.error = core::bounded_line(e.what());
            }
            std::cout << session::reply_json(reply, session) << std::endl;
        } else {
            const session::Command command = session::parse_command(line);
            if (command.name.empty()) continue;
            reply = session::execute(session, command);
            if (reply.ok) {
                const std::string out = session::reply_text(reply, session);
                if (!out.empty()) std::cout << out << std::endl;
            } else {
                std::cout.flush();
                std::cerr << "phasespace: error: " << reply.error << std::endl;
            }
        }
        if (reply.quit) break;
        if (stop.signal() != 0) {
            if (!terminal) return exit_code::signal_base + stop.signal();
            stop.clear();  // at a terminal, Ctrl-C stops what runs, not the session
        }
    }
    if (stop.signal() != 0) return exit_code::signal_base + stop.signal();
    return exit_code::ok;
}

}  // namespace

void add_interactive_command(CLI::App& app, int& status) {
    const auto [cmd, o] = add_command<InteractiveOptions>(
        app, status, run_interactive, "interactive",
        "Explore a scene live: set keys, step, run, show, render, animate, save; one command "
        "per line on stdin (help lists them), the preview PNG rewritten after every change. "
        "Exit codes (the table of every command, see phasespace --help): 0 at the end of input "
        "or quit, 2 bad usage or scene, 3 unreadable input, 5 environment failure (GL, "
        "shaders), 130/143 SIGINT/SIGTERM in piped mode");
    cmd->add_option("scene", o->scene, "Scene file (TOML); default: the five-schemes figure");
    cmd->add_option("--preview", o->preview, "The preview PNG, rewritten after every change")
        ->capture_default_str();
    cmd->add_flag("--no-preview", o->no_preview, "Write no preview");
    cmd->add_flag("--json", o->json,
                  "One JSON object per line in and out, e.g. "
                  "{\"cmd\":\"set\",\"key\":\"sim.dt\",\"value\":0.05}");
    cmd->add_option("--set", o->sets, "Override a scene key first: KEY=VALUE (repeatable)");
    add_figure_flags(*cmd, o->figure);
    add_asset_flags(*cmd, o->assets);
    add_budget_option(*cmd, o->budgets);
    add_backend_option(*cmd, o->backend);
}

}  // namespace phasespace::app

// `phasespace serve [SCENE...]`: the renderer behind a local web page (server/server.h), until
// SIGINT or SIGTERM (exit 0).
#include <poll.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "app/render_options.h"
#include "core/bounded_read.h"
#include "core/error.h"
#include "core/process.h"
#include "core/stop.h"
#include "embedded/scenes.h"
#if PHASESPACE_WITH_SERVER
#include "server/server.h"
#endif
#include "session/session.h"

namespace phasespace::app {
namespace {

constexpr const char* kDefaultScenes[] = {"five-schemes.toml", "explicit-implicit.toml",
                                          "symplectic-limit.toml", "damped.toml", "ensemble.toml"};

struct ServeFlags {
    std::vector<std::string> scenes;
    std::string host = "127.0.0.1";
    int port = 8717;
    bool open = false;
    std::optional<std::string> allow_save;
    int contexts = 2;
    std::vector<std::string> sets, budgets;
    AssetFlags assets;
    render::Backend backend = render::Backend::auto_;
};

#if PHASESPACE_WITH_SERVER
std::vector<server::SceneSource> scene_sources(const ServeFlags& f) {
    std::vector<server::SceneSource> out;
    if (f.scenes.empty()) {
        for (const char* name : kDefaultScenes) {
            const auto bytes = embedded::scenes(name);
            if (bytes.empty()) throw Error(std::string("scene ") + name + " is not embedded");
            out.push_back({std::filesystem::path(name).stem().string(),
                           std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size()),
                           std::filesystem::path("assets/scenes") / name});
        }
        return out;
    }
    for (const std::string& path : f.scenes) {
        out.push_back({std::filesystem::path(path).stem().string(),
                       read_bounded(path, InputKind::scene), path});
    }
    return out;
}

bool loopback(const std::string& host) {
    return host == "127.0.0.1" || host == "localhost" || host == "::1" || host == "[::1]";
}

int run_serve(const ServeFlags& f) {
    if (f.port < 0 || f.port > 65535) throw InvalidInput("--port: expected 0 ... 65535");
    if (f.contexts < 1 || f.contexts > 16) throw InvalidInput("--contexts: expected 1 ... 16");
    core::StopSignals stop({.restart = true, .second_signal_ends = true});
    session::keep_freed_memory();
    server::ServeOptions o;
    o.host = f.host;
    o.port = f.port;
    o.scenes = scene_sources(f);
    o.overrides = f.sets;
    append_budget_overrides(f.budgets, o.overrides);
    o.backend = f.backend;
    o.render = render_overrides(f.assets);
    o.contexts = f.contexts;
    if (f.allow_save) {
        const std::filesystem::path dir(*f.allow_save);
        std::error_code ec;
        if (!std::filesystem::is_directory(dir, ec))
            throw InvalidInput("--allow-save: '" + *f.allow_save + "' is not a folder");
        o.allow_save = std::filesystem::canonical(dir, ec);
    }
    if (!loopback(f.host)) {
        std::cerr << "phasespace: warning: serving on " << f.host
                  << ", reachable from other machines; anyone with the URL's token can use it\n";
    }
    server::Server server(std::move(o));
    std::cout << server.url() << std::endl;
    std::unique_ptr<core::Child> browser;
    if (f.open) {
        try {
            // $BROWSER names the browser (as Python's webbrowser reads it), else xdg-open
            const char* named = std::getenv("BROWSER");
            core::SpawnOptions spawn;
            spawn.argv = {named != nullptr && *named != '\0' ? named : "xdg-open", server.url()};
            browser = std::make_unique<core::Child>(spawn);
        } catch (const Error& e) {
            std::cerr << "phasespace: warning: --open: " << e.what() << "\n";
        }
    }
    pollfd fd{stop.wake_fd(), POLLIN, 0};
    while (stop.signal() == 0) {
        if (::poll(&fd, 1, 1000) < 0 && errno != EINTR) break;
    }
    server.stop();
    std::cerr << "phasespace serve: stopped by " << core::signal_name(stop.signal()) << "\n";
    return exit_code::ok;
}

#else
/// The phasespace executable hands `serve` to phasespace-serve before parsing
/// (app/server_binary.h), so this is not reached.
int run_serve(const ServeFlags&) {
    throw Error("serve runs in phasespace-serve (app/server_binary.h)");
}
#endif

}  // namespace

void add_serve_command(CLI::App& app, int& status) {
    const auto [cmd, f] = add_command<ServeFlags>(
        app, status, run_serve, "serve",
        "Serve the renderer as a local web page: sliders for dt, m, k, c, q0, v0, the "
        "duration and the force law's parameters, a force selector, scheme toggles, the "
        "scene's TOML in an editor, a time scrubber, play (frames pushed as Server-Sent "
        "Events), PNG, PDF, SVG, GIF, MP4 and scene downloads. "
        "Prints one URL with an access token; every request needs it (then a cookie). Binds "
        "127.0.0.1 unless --host; writes nothing unless --allow-save. Exit codes (the table "
        "of every command, see phasespace --help): 0 stopped by SIGINT/SIGTERM, 2 bad usage or "
        "scene, 3 unreadable scene, 5 the port cannot be bound");
    cmd->add_option("scene", f->scenes,
                    "Scene files (TOML) the page can open; default: five lecture scenes");
    cmd->add_option("--host", f->host, "Address to bind; other than loopback warns")
        ->capture_default_str();
    cmd->add_option("--port", f->port, "Port (0: any free one, printed in the URL)")
        ->capture_default_str();
    cmd->add_flag("--open", f->open, "Open the URL with $BROWSER when set, else xdg-open");
    cmd->add_option("--allow-save", f->allow_save,
                    "A folder the page may save PNG and scene files into (nothing else is "
                    "written)");
    cmd->add_option("--contexts", f->contexts, "Render contexts (GL), 1 ... 16")
        ->capture_default_str();
    cmd->add_option("--set", f->sets, "Override a scene key of every scene: KEY=VALUE");
    add_asset_flags(*cmd, f->assets);
    add_budget_option(*cmd, f->budgets);
    add_backend_option(*cmd, f->backend);
}

}  // namespace phasespace::app

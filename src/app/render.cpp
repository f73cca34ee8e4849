// `phasespace render SCENE...`: scene files to PNG figures.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "app/options.h"
#include "app/render_options.h"
#include "app/render_watch.h"
#include "core/error.h"
#include "core/streams.h"
#include "figure/render.h"
#include "figure/scene_figure.h"
#include "io/atomic_file.h"
#include "io/png.h"
#include "plot/figure.h"

namespace phasespace::app {
namespace {

struct RenderOptions {
    std::vector<std::string> scenes;
    std::string output = "output";
    std::vector<std::string> sets, budgets;
    FigureFlags figure;
    AssetFlags assets;
    bool watch = false;
    render::Backend backend = render::Backend::auto_;
};

int run_render(const RenderOptions& o) {
    const std::vector<FlagOverride> flags = flag_overrides(o.figure);
    std::vector<std::string> sets = o.sets;
    append_budget_overrides(o.budgets, sets);
    for (const FlagOverride& f : flags) sets.push_back(f.set);
    check_output_extension(o.output, {".png"}, true, "-o", "render");
    const figure::RenderOverrides overrides = render_overrides(o.assets);
    if (o.scenes.size() > 1 && std::filesystem::path(o.output).extension() == ".png") {
        throw InvalidInput("-o " + o.output + ": one file name for " +
                           std::to_string(o.scenes.size()) + " scenes; give a folder");
    }
    StopSignals stop;
    if (o.watch) {
        // a scene that does not parse is rendered once it does, but a path that is not a file
        // cannot be watched: load_scene's ReadError for it
        for (const std::string& path : o.scenes) {
            std::error_code ec;
            if (!std::filesystem::is_regular_file(path, ec)) (void)scene::load_scene(path, sets);
        }
        figure::SceneRenderer renderer(o.backend, overrides);
        WatchParams p;
        p.scenes.assign(o.scenes.begin(), o.scenes.end());
        p.sets = sets;
        p.output = o.output;
        p.overrides = overrides;
        p.message = [flags](const std::string& m) { return name_flags(m, flags); };
        return watch_scenes(p, renderer, stop);
    }
    // Validate every scene before rendering any.
    std::vector<scene::Scene> scenes;
    try {
        for (const std::string& path : o.scenes) scenes.push_back(scene::load_scene(path, sets));
    } catch (const InvalidInput& e) {
        throw InvalidInput(name_flags(e.what(), flags));
    }
    const bool single = scenes.size() == 1;
    // every output before any work: none may be an input, no two the same file
    for (const scene::Scene& s : scenes) {
        const std::filesystem::path dest = figure::output_path(s, o.output, single);
        io::claim_output(
            dest, single ? std::string("-o")
                         : "-o " + o.output + " (figure.output of " + s.source.string() + ")");
    }
    figure::SceneRenderer renderer(o.backend, overrides);
    for (std::size_t i = 0; i < scenes.size(); ++i) {
        const scene::Scene& s = scenes[i];
        const auto start = std::chrono::steady_clock::now();
        std::filesystem::path dest;
        try {
            dest = render_scene_file(renderer, s, o.output, single, stop);
        } catch (const Interrupted& e) {
            throw Interrupted(e.signal(), e.what_undone() + " (" + std::to_string(i) + " of " +
                                              std::to_string(scenes.size()) + " scenes written)");
        }
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        // a PNG sent to a device or pipe (-o /dev/stdout) is not followed by its name
        if (!io::is_stream_output(dest) && !core::stdout_claimed()) {
            std::cout << dest.string() << "\n";
        }
        std::cerr << "phasespace: rendered " << s.source.string() << " in " << static_cast<int>(ms)
                  << " ms\n";
    }
    return exit_code::ok;
}

}  // namespace

void add_render_command(CLI::App& app, int& status) {
    auto o = std::make_shared<RenderOptions>();
    CLI::App* cmd = app.add_subcommand(
        "render",
        "Render scene files to PNG figures. Exit codes (the table of every command, see "
        "phasespace --help): 0 done, 2 bad usage or scene, 3 unreadable input, 4 unwritable "
        "output, 5 environment failure (GL, shaders), 130/143 stopped by SIGINT/SIGTERM "
        "(--watch: 0)");
    cmd->add_option("scenes", o->scenes, "Scene files (TOML)")->required();
    cmd->add_option("--output,-o", o->output,
                    "A .png file (one scene) or a folder (default: output)")
        ->capture_default_str();
    cmd->add_option("--set", o->sets,
                    "Override a scene key: KEY=VALUE, e.g. sim.dt=0.05 "
                    "(repeatable)");
    add_figure_flags(*cmd, o->figure);
    add_asset_flags(*cmd, o->assets);
    add_budget_option(*cmd, o->budgets);
    cmd->add_flag("--watch,-w", o->watch,
                  "Render, then render again whenever a scene file (or the --font file, or a "
                  "shader in --shader-dir) changes, until SIGINT or SIGTERM (exit code 0)");
    add_backend_option(*cmd, o->backend);
    cmd->callback([o, &status] { status = run_render(*o); });
}

}  // namespace phasespace::app

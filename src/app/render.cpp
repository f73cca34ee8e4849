// `phasespace render SCENE...`: scene files to PNG figures.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <iostream>
#include <memory>
#include <optional>
#include <span>

#include "app/commands.h"
#include "app/density_counts.h"
#include "app/options.h"
#include "app/render_options.h"
#include "app/render_watch.h"
#include "core/bounded_read.h"
#include "core/error.h"
#include "core/streams.h"
#include "figure/density_stream.h"
#include "figure/render.h"
#include "figure/scene_figure.h"
#include "io/atomic_file.h"
#include "io/png.h"
#include "plot/figure.h"
#include "render/vector.h"
#include "scene/names.h"

namespace phasespace::app {
namespace {

struct RenderOptions {
    std::vector<std::string> scenes;
    std::string output = "output";
    std::vector<std::string> sets, budgets;
    FigureFlags figure;
    AssetFlags assets;
    std::optional<std::string> format;
    bool watch = false;
    render::Backend backend = render::Backend::auto_;
    std::string springs, density_counts, density_from;
};

/// render --density-counts (with --springs) or --density-from: one scene, density panels only.
int render_density_shard(const RenderOptions& o, const std::vector<std::string>& sets,
                         const figure::RenderOverrides& overrides) {
    if (o.scenes.size() != 1 || o.watch || !o.density_counts.empty() == !o.density_from.empty())
        throw InvalidInput(
            "--density-counts and --density-from: one scene, one of them, without --watch");
    const scene::Scene s = scene::load_scene(o.scenes[0], sets);
    if (!o.density_counts.empty()) {
        check_output_extension(o.density_counts, {".npy"}, false, "--density-counts", "render");
        io::claim_output(o.density_counts, "--density-counts");
        const StopSignals stop;  // seen between tiles of springs: nothing is written then
        figure::SceneRenderer renderer(o.backend, overrides);
        write_density_counts(renderer, s, o.springs, o.density_counts, stop.token());
        return exit_code::ok;
    }
    if (!o.springs.empty()) throw InvalidInput("--springs: only with --density-counts");
    note_input(o.density_from);
    const std::filesystem::path dest = figure::output_path(s, o.output, true, scene::Format::png);
    io::claim_output(dest, "-o");
    figure::SceneRenderer renderer(o.backend, overrides);
    render_density_from(renderer, s, o.density_from, dest);
    if (!io::is_stream_output(dest) && !core::stdout_claimed()) std::cout << dest.string() << "\n";
    return exit_code::ok;
}

/// Several scenes as the pages of one PDF (a handout), in the order given.
int render_handout(figure::SceneRenderer& renderer, const std::vector<scene::Scene>& scenes,
                   const std::filesystem::path& dest, const StopSignals& stop) {
    render::VectorDocument document(figure::vector_params(scene::Format::pdf));
    const std::string not_written = dest.string() + " was not written";
    for (std::size_t i = 0; i < scenes.size(); ++i) {
        const scene::Scene& s = scenes[i];
        const auto start = std::chrono::steady_clock::now();
        try {
            stop.check(not_written);
            if (figure::density_streams(s)) {
                figure::StreamOptions streamed;  // no trajectory: figure/density_stream.h
                streamed.stop = stop.token();
                streamed.undone = not_written;
                renderer.render_page(s, document, streamed);
            } else {
                const std::vector<sim::BatchRun> runs =
                    figure::simulate_scene(s, false, stop.token());
                stop.check(not_written);
                renderer.render_page(s, runs, document);
            }
        } catch (const Interrupted& e) {
            throw Interrupted(e.signal(), e.what_undone() + " (" + std::to_string(i) + " of " +
                                              std::to_string(scenes.size()) + " pages drawn)");
        }
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        std::cerr << "phasespace: page " << i + 1 << ": " << s.source.string() << " in "
                  << static_cast<int>(ms) << " ms\n";
    }
    const std::string bytes = document.finish();
    stop.check(not_written);
    io::write_file_atomic(dest, std::as_bytes(std::span(bytes.data(), bytes.size())));
    if (!io::is_stream_output(dest) && !core::stdout_claimed()) {
        std::cout << dest.string() << "\n";
    }
    return exit_code::ok;
}

int run_render(const RenderOptions& o) {
    const std::vector<FlagOverride> flags = flag_overrides(o.figure);
    std::vector<std::string> sets = o.sets;
    append_budget_overrides(o.budgets, sets);
    for (const FlagOverride& f : flags) sets.push_back(f.set);
    check_output_extension(o.output, {".png", ".pdf", ".svg"}, true, "-o", "render");
    const figure::RenderOverrides overrides = render_overrides(o.assets);
    if (!o.density_counts.empty() || !o.density_from.empty())
        return render_density_shard(o, sets, overrides);
    if (!o.springs.empty()) throw InvalidInput("--springs: only with --density-counts");
    std::optional<scene::Format> forced;
    if (o.format) forced = scene::kFormatNames.find(*o.format);
    const std::optional<scene::Format> named = figure::format_of(o.output);
    if (forced && named && *forced != *named) {
        throw InvalidInput("--format " + *o.format + ": -o " + o.output + " names a " +
                           figure::extension_of(*named) + " file");
    }
    const bool handout = o.scenes.size() > 1 && named == scene::Format::pdf;
    if (o.scenes.size() > 1 && named && !handout) {
        throw InvalidInput("-o " + o.output + ": one file name for " +
                           std::to_string(o.scenes.size()) + " scenes; give a folder" +
                           (named == scene::Format::png ? "" : " or a .pdf (one page per scene)"));
    }
    if (handout && o.watch) {
        throw InvalidInput("--watch: -o " + o.output +
                           " (several scenes into one PDF) is not watched; give a folder");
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
        p.format = forced;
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
    if (handout) {
        io::claim_output(o.output, "-o");
        figure::SceneRenderer renderer(o.backend, overrides);
        return render_handout(renderer, scenes, o.output, stop);
    }
    const bool single = scenes.size() == 1;
    // every output before any work: none may be an input, no two the same file
    for (const scene::Scene& s : scenes) {
        const std::filesystem::path dest = figure::output_path(s, o.output, single, forced);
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
            dest = render_scene_file(renderer, s, o.output, single, stop, forced);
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
    const auto [cmd, o] = add_command<RenderOptions>(
        app, status, run_render, "render",
        "Render scene files to PNG, PDF or SVG figures (by -o's extension, --format or the "
        "scene's figure.format; several scenes and -o FILE.pdf: one page per scene). Exit codes "
        "(the table of every command, see "
        "phasespace --help): 0 done, 2 bad usage or scene, 3 unreadable input, 4 unwritable "
        "output, 5 environment failure (GL, shaders), 130/143 stopped by SIGINT/SIGTERM "
        "(--watch: 0)");
    cmd->add_option("scenes", o->scenes, "Scene files (TOML)")->required();
    cmd->add_option(
           "--output,-o", o->output,
           "A .png, .pdf or .svg file (one scene), a .pdf for several (a handout: one page per "
           "scene, in order), or a folder (default: output)")
        ->capture_default_str();
    cmd->add_option("--set", o->sets,
                    "Override a scene key: KEY=VALUE, e.g. sim.dt=0.05 "
                    "(repeatable)");
    cmd->add_option("--format", o->format,
                    "png, pdf or svg: the format of the figures written into a folder (default: "
                    "the scene's figure.format, else png)")
        ->check(CLI::IsMember({"png", "pdf", "svg"}));
    add_figure_flags(*cmd, o->figure);
    add_asset_flags(*cmd, o->assets);
    add_budget_option(*cmd, o->budgets);
    cmd->add_flag("--watch,-w", o->watch,
                  "Render, then render again whenever a scene file (or the --font file, or a "
                  "shader in --shader-dir) changes, until SIGINT or SIGTERM (exit code 0)");
    add_backend_option(*cmd, o->backend);
    cmd->add_option("--density-counts", o->density_counts,
                    "Write the counts of the scene's density panels (phase, draw = \"density\", "
                    "fixed limits, no overlays) to this .npy (uint32, the panels' bins in order) "
                    "instead of a figure; with --springs, of those springs only (a shard, summed "
                    "by `merge --density`)");
    cmd->add_option("--springs", o->springs,
                    "A:B: with --density-counts, only springs A to B - 1 of the ensemble "
                    "(0-based, as simulate --springs)");
    cmd->add_option("--density-from", o->density_from,
                    "Draw the density panels from these counts (--density-counts, or their sum "
                    "by `merge --density`) instead of stepping the springs; a PNG");
}

}  // namespace phasespace::app

// `phasespace render SCENE...`: scene files to PNG figures.
#include "app/render.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "app/render_options.h"
#include "app/render_watch.h"
#include "app/scene_figure.h"
#include "core/error.h"
#include "io/png.h"
#include "plot/figure.h"

namespace phasespace::app {
namespace {

struct RenderOptions {
    std::vector<std::string> scenes;
    std::string output = "output";
    std::vector<std::string> sets;
    FigureFlags figure;
    std::optional<std::string> font, shader_dir;
    bool watch = false;
    render::Backend backend = render::Backend::auto_;
};

RenderOverrides render_overrides(const RenderOptions& o) {
    RenderOverrides r;
    if (o.font) r.font = *o.font;
    if (o.shader_dir) {
        std::error_code ec;
        if (!std::filesystem::is_directory(*o.shader_dir, ec)) {
            throw InvalidInput("--shader-dir " + *o.shader_dir + ": no such folder");
        }
        r.shader_dir = *o.shader_dir;
    }
    return r;
}

/// The renderer, with the --font file loaded: a font that cannot be loaded is a bad value.
SceneRenderer make_renderer(render::Backend backend, const RenderOverrides& overrides) {
    try {
        return SceneRenderer(backend, overrides);
    } catch (const Error& e) {
        throw InvalidInput(std::string("--font: ") + e.what());
    }
}

int run_render(const RenderOptions& o) {
    const std::vector<FlagOverride> flags = flag_overrides(o.figure);
    std::vector<std::string> sets = o.sets;
    for (const FlagOverride& f : flags) sets.push_back(f.set);
    const RenderOverrides overrides = render_overrides(o);
    if (o.scenes.size() > 1 && std::filesystem::path(o.output).extension() == ".png") {
        throw InvalidInput("-o " + o.output + ": one file name for " +
                           std::to_string(o.scenes.size()) + " scenes; give a folder");
    }
    StopSignals stop;
    if (o.watch) {
        SceneRenderer renderer = make_renderer(o.backend, overrides);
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
    SceneRenderer renderer = make_renderer(o.backend, overrides);
    for (std::size_t i = 0; i < scenes.size(); ++i) {
        const scene::Scene& s = scenes[i];
        const auto start = std::chrono::steady_clock::now();
        std::filesystem::path dest;
        try {
            dest = render_scene_file(renderer, s, o.output, single, stop);
        } catch (const Interrupted& e) {
            throw Interrupted(stop.signal(), std::string(e.what()) + " (" + std::to_string(i) +
                                                 " of " + std::to_string(scenes.size()) +
                                                 " scenes written)");
        }
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        // a PNG sent to a device or pipe (-o /dev/stdout) is not followed by its name
        if (!dest.string().starts_with("/dev/") && std::filesystem::is_regular_file(dest)) {
            std::cout << dest.string() << "\n";
        }
        std::cerr << "phasespace: rendered " << s.source.string() << " in " << static_cast<int>(ms)
                  << " ms\n";
    }
    return exit_code::ok;
}

}  // namespace

SceneRenderer::SceneRenderer(render::Backend backend, RenderOverrides overrides)
    : backend_(backend), overrides_(std::move(overrides)) {
    if (!overrides_.font.empty()) font_ = render::Font::load(overrides_.font);
}

void SceneRenderer::reload() {
    std::optional<render::Font> font;  // loaded first: a font that fails keeps the old one
    if (!overrides_.font.empty()) font = render::Font::load(overrides_.font);
    canvas_.reset();
    font_ = std::move(font);
}

int cpu_lines_min_segments(const scene::Scene& s) {
    // Orbits the scene draws (springs x schemes x dt values): at least this many, and its
    // opaque solid lines all go to the CPU line path, else all to GL. Decided for the whole
    // scene, not per batch of draws, and not from the run's length, so that a still, every
    // frame of its animation (which adds its lines piece by piece over a saved layer, and
    // equals the still of the scene stopped at the frame's time) and every shard draw each
    // line the same way, to the byte.
    constexpr std::size_t cpu_lines_scene_orbits = 200;
    // springs: every combination of initial state x m x k x c (counted, not built)
    const std::size_t orbits = scene::initial_states(s).size() * s.model.m.size() *
                               s.model.k.size() * s.model.c.size() * s.sim.schemes.size() *
                               s.sim.dt.size();
    return orbits >= cpu_lines_scene_orbits ? 0 : -1;
}

render::Canvas& SceneRenderer::canvas_for(const scene::Scene& s) {
    if (!canvas_ || scale_ != s.figure.scale || samples_ != s.figure.samples) {
        canvas_.reset();
        render::RenderParams p;
        p.width = s.figure.width;
        p.height = s.figure.height;
        p.scale = s.figure.scale;
        p.samples = s.figure.samples;
        p.backend = backend_;
        p.shader_dir = overrides_.shader_dir;
        canvas_.emplace(p);
        if (font_) canvas_->set_font(*font_);
        scale_ = s.figure.scale;
        samples_ = s.figure.samples;
    }
    canvas_->resize(s.figure.width, s.figure.height);
    canvas_->set_cpu_lines_min_segments(cpu_lines_min_segments(s));
    return *canvas_;
}

io::Image SceneRenderer::render(const scene::Scene& s) { return render(s, simulate_scene(s)); }

io::Image SceneRenderer::render(const scene::Scene& s, const std::vector<sim::BatchRun>& runs) {
    const SceneFigure fig = build_scene_figure(s, runs);
    render::Canvas& canvas = canvas_for(s);
    layout_ =
        plot::draw_figure(fig.figure, scene_theme(s), canvas, s.figure.width, s.figure.height);
    return canvas.render();
}

std::filesystem::path output_path(const scene::Scene& s, const std::filesystem::path& output,
                                  bool single) {
    if (single && output.extension() == ".png") return output;
    // a device or pipe (/dev/stdout, /dev/full, a FIFO) is written to, not made a folder
    std::error_code ec;
    const auto status = std::filesystem::status(output, ec);
    if (single && !ec && std::filesystem::exists(status) &&
        !std::filesystem::is_directory(status) &&
        (!std::filesystem::is_regular_file(status) || output.string().starts_with("/dev/"))) {
        return output;
    }
    std::string name = s.figure.output;
    if (name.empty()) name = s.source.stem().string() + ".png";
    return output / name;
}

void add_render_command(CLI::App& app, int& status) {
    auto o = std::make_shared<RenderOptions>();
    CLI::App* cmd = app.add_subcommand(
        "render",
        "Render scene files to PNG figures. Exit codes: 0 done, 1 failure, 2 bad usage, 130/143 "
        "stopped by SIGINT/SIGTERM (--watch: 0)");
    cmd->add_option("scenes", o->scenes, "Scene files (TOML)")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--output,-o", o->output,
                    "A .png file (one scene) or a folder (default: output)")
        ->capture_default_str();
    cmd->add_option("--set", o->sets,
                    "Override a scene key: KEY=VALUE, e.g. sim.dt=0.05 "
                    "(repeatable)");
    add_figure_flags(*cmd, o->figure);
    cmd->add_option("--font", o->font, "A TrueType font for all text (default: DejaVu Sans)")
        ->check(CLI::ExistingFile);
    cmd->add_option("--shader-dir", o->shader_dir,
                    "A folder of GLSL sources replacing the embedded shaders (default: "
                    "$PHASESPACE_SHADER_DIR if set)");
    cmd->add_flag("--watch,-w", o->watch,
                  "Render, then render again whenever a scene file (or the --font file, or a "
                  "shader in --shader-dir) changes, until SIGINT or SIGTERM (exit code 0)");
    add_backend_option(*cmd, o->backend);
    cmd->callback([o, &status] { status = run_render(*o); });
}

}  // namespace phasespace::app

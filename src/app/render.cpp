// `phasespace render SCENE...`: scene files to PNG figures.
#include "app/render.h"

#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "app/render_options.h"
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
    std::optional<int> width, height;
    std::optional<float> scale;
    std::optional<std::string> theme;
    render::Backend backend = render::Backend::auto_;
};

int run_render(const RenderOptions& o) {
    std::vector<std::string> sets = o.sets;
    if (o.width) sets.push_back("figure.width=" + std::to_string(*o.width));
    if (o.height) sets.push_back("figure.height=" + std::to_string(*o.height));
    if (o.scale) sets.push_back("figure.scale=" + std::to_string(*o.scale));
    if (o.theme) sets.push_back("figure.theme=\"" + *o.theme + "\"");
    // Validate every scene before rendering any.
    std::vector<scene::Scene> scenes;
    for (const std::string& path : o.scenes) scenes.push_back(scene::load_scene(path, sets));
    const bool single = scenes.size() == 1;
    if (!single && std::filesystem::path(o.output).extension() == ".png") {
        throw InvalidInput("-o " + o.output + ": one file name for " +
                           std::to_string(scenes.size()) + " scenes; give a folder");
    }
    SceneRenderer renderer(o.backend);
    for (const scene::Scene& s : scenes) {
        const auto start = std::chrono::steady_clock::now();
        const io::Image image = renderer.render(s);
        const std::filesystem::path dest = output_path(s, o.output, single);
        io::write_png(dest, image);
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        std::cout << dest.string() << "\n";
        std::cerr << "phasespace: rendered " << s.source.string() << " in " << static_cast<int>(ms)
                  << " ms\n";
    }
    return exit_code::ok;
}

}  // namespace

render::Canvas& SceneRenderer::canvas_for(const scene::Scene& s) {
    if (!canvas_ || scale_ != s.figure.scale || samples_ != s.figure.samples) {
        canvas_.reset();
        render::RenderParams p;
        p.width = s.figure.width;
        p.height = s.figure.height;
        p.scale = s.figure.scale;
        p.samples = s.figure.samples;
        p.backend = backend_;
        canvas_.emplace(p);
        scale_ = s.figure.scale;
        samples_ = s.figure.samples;
    }
    canvas_->resize(s.figure.width, s.figure.height);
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
    std::string name = s.figure.output;
    if (name.empty()) name = s.source.stem().string() + ".png";
    return output / name;
}

void add_render_command(CLI::App& app, int& status) {
    auto o = std::make_shared<RenderOptions>();
    CLI::App* cmd = app.add_subcommand("render", "Render scene files to PNG figures");
    cmd->add_option("scenes", o->scenes, "Scene files (TOML)")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--output,-o", o->output,
                    "A .png file (one scene) or a folder (default: output)")
        ->capture_default_str();
    cmd->add_option("--set", o->sets,
                    "Override a scene key: KEY=VALUE, e.g. sim.dt=0.05 "
                    "(repeatable)");
    cmd->add_option("--width", o->width, "Figure width [logical px]");
    cmd->add_option("--height", o->height, "Figure height [logical px]");
    cmd->add_option("--scale", o->scale, "Output pixels per logical pixel (2, 3 for print)");
    cmd->add_option("--theme", o->theme, "light, dark or transparent");
    add_backend_option(*cmd, o->backend);
    cmd->callback([o, &status] { status = run_render(*o); });
}

}  // namespace phasespace::app

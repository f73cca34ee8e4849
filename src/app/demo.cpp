// `phasespace demo`: the main job, the lecture figure set rendered into output/.
#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
#include <memory>
#include <string>

#include "animation/animate.h"
#include "app/commands.h"
#include "app/options.h"
#include "app/render_options.h"
#include "core/error.h"
#include "embedded/scenes.h"
#include "figure/render.h"
#include "io/atomic_file.h"
#include "io/png.h"

namespace phasespace::app {
namespace {

/// The lecture figure set, in lecture order (assets/scenes/, compiled into the binary).
constexpr const char* kLectureScenes[] = {
    "phase-plane.toml",
    "five-schemes.toml",
    "explicit-implicit.toml",
    "symplectic-ellipse.toml",
    "symplectic-limit.toml",
    "phase-area.toml",
    "energy.toml",
    "positions.toml",
    "stability.toml",
    "stability-sweep.toml",
    "eigenvalues.toml",
    "convergence.toml",
    "damped.toml",
    "ensemble.toml",
    "duffing-double-well.toml",
    "pendulum.toml",
    "van-der-pol.toml",
    "driven-damped.toml",
    "stiff-spring.toml",
};

/// The lecture animations, written as GIFs next to the figures.
constexpr const char* kLectureAnimations[] = {
    "euler-spirals-animation.toml",
    "phase-area-animation.toml",
    "rk4-heun-animation.toml",
};

struct DemoOptions {
    std::string output = "output";
    render::Backend backend = render::Backend::auto_;
};

int run_demo(const DemoOptions& o) {
    if (!names_a_folder(o.output)) {
        throw InvalidInput("-o '" + o.output +
                           "': demo writes a folder of figures (end the folder's name with /)");
    }
    const auto start = std::chrono::steady_clock::now();
    const auto load = [](const char* name) {
        const auto bytes = embedded::scenes(name);
        if (bytes.empty()) throw Error(std::string("lecture scene ") + name + " is not embedded");
        return scene::parse_scene(
            std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()),
            std::filesystem::path("assets/scenes") / name);
    };
    std::vector<scene::Scene> scenes, animations;
    for (const char* name : kLectureScenes) scenes.push_back(load(name));
    for (const char* name : kLectureAnimations)
        animations.push_back(animation::animation_scene(load(name)));
    // every output before any work (two lecture scenes must not share a figure.output)
    for (const scene::Scene& s : scenes) {
        io::claim_output(figure::output_path(s, o.output, false, scene::Format::png), "-o");
    }
    for (const scene::Scene& s : animations) {
        io::claim_output(std::filesystem::path(o.output) / (s.source.stem().string() + ".gif"),
                         "-o");
    }
    figure::SceneRenderer renderer(o.backend);
    for (const scene::Scene& s : scenes) {
        const std::filesystem::path dest =
            figure::output_path(s, o.output, false, scene::Format::png);
        io::write_png(dest, renderer.render(s));
        std::cout << dest.string() << "\n";
    }
    for (const scene::Scene& s : animations) {
        animation::AnimateParams p;
        p.output = std::filesystem::path(o.output) / (s.source.stem().string() + ".gif");
        p.format = animation::AnimationFormat::gif;
        animation::animate_scene(renderer, s, p);
        std::cout << p.output.string() << "\n";
    }
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cerr << "phasespace: rendered " << scenes.size() << " figures and " << animations.size()
              << " animations in " << s << " s\n";
    return exit_code::ok;
}

}  // namespace

void add_demo_command(CLI::App& app, int& status) {
    const auto [cmd, o] = add_command<DemoOptions>(
        app, status, run_demo, "demo",
        "Run the main job: render the lecture figure set into the output folder");
    cmd->add_option("--output,-o", o->output, "Folder to write into")->capture_default_str();
    add_backend_option(*cmd, o->backend);
}

}  // namespace phasespace::app

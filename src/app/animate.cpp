// `phasespace animate SCENE`: scene files to PNG frames, animated GIFs or videos.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "animation/animate.h"
#include "app/commands.h"
#include "app/options.h"
#include "app/render_options.h"
#include "core/bounded_read.h"
#include "core/error.h"
#include "core/format.h"
#include "core/stop.h"
#include "core/streams.h"
#include "figure/render.h"
#include "io/atomic_file.h"
#include "scene/scene.h"

namespace phasespace::app {
namespace {

struct AnimateOptions {
    std::string scene;
    std::optional<std::string> output, format, frames, from_frames;
    std::optional<double> fps;
    std::vector<std::string> sets, budgets;
    int loop = 0;
    bool quiet = false;
    AssetFlags assets;
    render::Backend backend = render::Backend::auto_;
};

/// "A:B", "A:", ":B" or "A" (1-based, inclusive) -> 0-based first, last (-1 = the end).
std::pair<std::int64_t, std::int64_t> parse_frame_range(const std::string& text) {
    const auto number = [&](const std::string& part, std::int64_t fallback) -> std::int64_t {
        if (part.empty()) return fallback;
        std::size_t used = 0;
        long long v = 0;
        try {
            v = std::stoll(part, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != part.size() || v < 1) {
            throw InvalidInput("--frames " + text +
                               ": expected A:B with frame numbers >= 1 (frame_00001.png is 1)");
        }
        return v;
    };
    const std::size_t colon = text.find(':');
    if (colon == std::string::npos) {
        const std::int64_t k = number(text, 1);
        return {k - 1, k - 1};
    }
    const std::int64_t a = number(text.substr(0, colon), 1);
    const std::int64_t b = number(text.substr(colon + 1), 0);
    return {a - 1, b - 1};
}

int run_animate(const AnimateOptions& o) {
    std::vector<std::string> sets = o.sets;
    append_budget_overrides(o.budgets, sets);
    if (o.fps && !(std::isfinite(*o.fps) && *o.fps > 0)) {
        throw InvalidInput("--fps " + format_number(*o.fps) +
                           ": expected a positive finite number");
    }
    if (o.output)
        check_output_extension(*o.output, {".gif", ".mp4", ".webm"}, true, "-o", "animate");
    if (o.fps) sets.push_back("animation.fps=" + std::to_string(*o.fps));
    if (o.scene.empty() && !o.from_frames)
        throw InvalidInput("animate: a SCENE file is needed (or --from-frames DIR)");
    std::error_code ec;
    if (o.from_frames && !std::filesystem::is_directory(*o.from_frames, ec)) {
        throw ReadError("--from-frames " + *o.from_frames + ": no such folder");
    }
    const figure::RenderOverrides overrides = render_overrides(o.assets);
    std::optional<scene::Scene> loaded;
    if (!o.scene.empty()) loaded = animation::animation_scene(scene::load_scene(o.scene, sets));
    animation::AnimateParams p;
    if (o.format) {
        const std::pair<const char*, animation::AnimationFormat> names[] = {
            {"frames", animation::AnimationFormat::frames},
            {"gif", animation::AnimationFormat::gif},
            {"mp4", animation::AnimationFormat::mp4},
            {"webm", animation::AnimationFormat::webm}};
        bool found = false;
        for (const auto& [name, f] : names)
            if (*o.format == name) p.format = f, found = true;
        if (!found) {
            throw InvalidInput("--format " + *o.format + ": expected frames, gif, mp4 or webm");
        }
    } else {
        p.format = o.output ? animation::format_of(*o.output) : animation::AnimationFormat::gif;
    }
    if (o.output) {
        p.output = *o.output;
    } else {
        const char* ext[] = {"", ".gif", ".mp4", ".webm"};
        const std::string stem =
            loaded ? loaded->source.stem().string()
                   : std::filesystem::path(*o.from_frames).lexically_normal().filename().string();
        p.output = std::filesystem::path("output") / (stem + ext[static_cast<int>(p.format)]);
    }
    if (o.frames) std::tie(p.first, p.last) = parse_frame_range(*o.frames);
    if (o.from_frames) note_input(*o.from_frames);
    io::claim_output(p.output, "-o");
    p.loop = o.loop;
    p.progress = !o.quiet && ::isatty(STDERR_FILENO);
    // every wait polls the stop token (ffmpeg's pipe and exit too); a second signal ends the
    // process at once
    const core::StopSignals stop({.restart = true, .second_signal_ends = true});
    p.stop = stop.token();
    const auto start = std::chrono::steady_clock::now();
    std::int64_t n = 0;
    if (o.from_frames) {
        const double fps = o.fps ? *o.fps : loaded ? animation::plan_frames(*loaded).fps : 30.0;
        n = animation::assemble_frames(*o.from_frames, fps, p);
    } else {
        figure::SceneRenderer renderer(o.backend, overrides);
        n = animation::animate_scene(renderer, *loaded, p);
    }
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // nothing but the animation goes to stdout when it is the output
    if (!io::is_stream_output(p.output) && !core::stdout_claimed()) {
        std::cout << p.output.string() << "\n";
    }
    if (!o.quiet) {
        std::fprintf(stderr, "phasespace: animated %s: %lld frames in %.2f s (%.1f frames/s)\n",
                     loaded ? loaded->source.string().c_str() : o.from_frames->c_str(),
                     static_cast<long long>(n), secs,
                     secs > 0 ? static_cast<double>(n) / secs : 0.0);
    }
    return exit_code::ok;
}

}  // namespace

void add_animate_command(CLI::App& app, int& status) {
    const auto [cmd, o] = add_command<AnimateOptions>(
        app, status, run_animate, "animate",
        "Animate a scene: PNG frames, an animated GIF, or MP4/WebM through ffmpeg. Exit codes "
        "(the table of every command, see phasespace --help): 0 done, 2 bad usage or scene, 3 "
        "unreadable input, 4 unwritable output, 5 environment failure (GL, shaders, ffmpeg), "
        "130/143 stopped by SIGINT/SIGTERM");
    cmd->add_option("scene", o->scene,
                    "Scene file (TOML); its [animation] table sets the timing (optional with "
                    "--from-frames)");
    cmd->add_option("--from-frames", o->from_frames,
                    "Build the GIF or video -o names from the frame_N.png files of this folder "
                    "(e.g. shards of --format frames); fps from --fps, else the scene, else 30");
    cmd->add_option("--output,-o", o->output,
                    "A .gif, .mp4 or .webm file, else a folder of frames (default: "
                    "output/SCENE.gif)");
    cmd->add_option("--format", o->format,
                    "frames, gif, mp4 or webm (default: from the output's extension)");
    cmd->add_option("--fps", o->fps, "Frames per second (sets animation.fps)");
    cmd->add_option("--frames", o->frames,
                    "Render only frames A:B (1-based, inclusive; A: and :B too), the same bytes "
                    "as in a full run");
    cmd->add_option("--set", o->sets, "Override a scene key: KEY=VALUE (repeatable)");
    cmd->add_option("--loop", o->loop, "GIF loop count: 0 = forever, N = N more times, -1 = once")
        ->capture_default_str()
        ->check(CLI::Range(-1, 65535));
    cmd->add_flag("--quiet,-q", o->quiet, "No progress and summary on stderr");
    add_asset_flags(*cmd, o->assets);
    add_budget_option(*cmd, o->budgets);
    add_backend_option(*cmd, o->backend);
}

}  // namespace phasespace::app

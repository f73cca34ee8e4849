// A scene animated frame by frame: its runs recorded as far as each frame's time, rendered, and
// handed to the sink of the output's format.
#include "animation/animate.h"

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "animation/frame_renderer.h"
#include "animation/streamed_frames.h"
#include "core/error.h"
#include "figure/runs.h"
#include "io/png.h"
#include "scene/cost.h"
#include "sim/registry.h"

namespace phasespace::animation {
namespace {

/// The scene's runs, schemes x dt in that order (the order of figure::simulate_scene).

std::string seconds_text(double s) {
    char buf[32];
    if (s >= 60) {
        std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s) / 60,
                      static_cast<int>(s) % 60);
    } else {
        std::snprintf(buf, sizeof buf, "%.0fs", s);
    }
    return buf;
}

/// The progress line on stderr after `done` of `total` frames, rendered since `start`.
void print_progress(std::int64_t done, std::int64_t total,
                    std::chrono::steady_clock::time_point start) {
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double rate = secs > 0 ? static_cast<double>(done) / secs : 0;
    const int width = 30;
    const auto filled = static_cast<int>(width * done / total);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(width, '.');
    std::fprintf(stderr, "\r[%s] %lld/%lld frames  %.1f fps  %s left ", bar.c_str(),
                 static_cast<long long>(done), static_cast<long long>(total), rate,
                 seconds_text(rate > 0 ? static_cast<double>(total - done) / rate : 0).c_str());
    if (done == total) std::fputc('\n', stderr);
}

/// The cost model's name of what `format` writes.
scene::Request cost_request(AnimationFormat format) {
    switch (format) {
        case AnimationFormat::frames:
            return scene::Request::frames;
        case AnimationFormat::gif:
            return scene::Request::gif;
        case AnimationFormat::mp4:
        case AnimationFormat::webm:
            break;
    }
    return scene::Request::video;
}

}  // namespace

sim::WindowedRecording record_scene(const scene::Scene& s) {
    std::vector<sim::RunSpec> specs;
    std::vector<sim::RunParams> params;
    for (const figure::SceneRun& run : figure::scene_runs(s)) {
        specs.push_back(run.spec);
        params.push_back(run.params);
    }
    return sim::WindowedRecording(specs, scene::make_ensemble(s), params);
}

std::int64_t animate_scene(figure::SceneRenderer& renderer, const scene::Scene& scene,
                           const AnimateParams& params) {
    // the cost model of these frames, before the energy pre-pass, the runs or any frame
    scene::check_cost(scene, scene::estimate_cost(scene, cost_request(params.format)),
                      scene.source.string() + ": ");
    const scene::Scene s = with_energy_limits(scene);
    const FramePlan plan = plan_frames(s);
    const std::int64_t first = params.first;
    const std::int64_t last = params.last < 0 ? plan.frames - 1 : params.last;
    if (first < 0 || last >= plan.frames || first > last) {
        throw InvalidInput("--frames: frames " + std::to_string(first + 1) + ":" +
                           std::to_string(last + 1) +
                           " are not within the animation's 1:" + std::to_string(plan.frames));
    }
    std::unique_ptr<FrameSink> sink = make_sink({.output = params.output,
                                                 .format = params.format,
                                                 .fps = plan.fps,
                                                 .frames = plan.frames,
                                                 .loop = params.loop,
                                                 .width = s.figure.width,
                                                 .height = s.figure.height,
                                                 .stop = params.stop});
    const auto stopped = [&] {
        params.stop.throw_if_requested(params.output.string() + " was not written");
    };
    const std::int64_t total = last - first + 1;
    if (figure::density_streams(s)) {
        // density panels only: the runs step from frame to frame and are binned as they go,
        // with no trajectory (streamed_frames.h); a shard steps to its first frame at once
        StreamedFrames streamed(s, {.first_spring = 0,
                                    .end_spring = static_cast<std::size_t>(-1),
                                    .stop = params.stop,
                                    .undone = params.output.string() + " was not written"});
        const auto start = std::chrono::steady_clock::now();
        io::Image image;
        for (std::int64_t k = first; k <= last; ++k) {
            streamed.render(renderer, k, image);
            sink->add_recycling(image, k);
            stopped();
            if (params.progress) print_progress(k - first + 1, total, start);
        }
        sink->finish();
        return total;
    }
    FrameRenderer frames(renderer, s);
    sim::WindowedRecording runs = record_scene(s);
    stopped();
    // a shard goes through the frames before its first as a full run does, without drawing
    // them: its memory is then that of a full run (flat), not the whole history up to `first`
    for (std::int64_t k = 0; k < first; ++k) {
        const std::vector<sim::BatchRun>& cut = runs.until(plan.time(k));
        frames.render(cut, nullptr);
        runs.release(frames.samples_needed(cut));
        stopped();
    }
    const auto start = std::chrono::steady_clock::now();
    io::Image image;
    std::vector<render::PixelRect> changed;
    for (std::int64_t k = first; k <= last; ++k) {
        const std::vector<sim::BatchRun>& cut = runs.until(plan.time(k));
        if (sink->takes_changes()) {
            // a video converts only what changed, from the renderer's own frame
            const io::Image& frame = frames.render_changes(cut, changed);
            runs.release(frames.samples_needed(cut));
            sink->add_changes(frame, changed, k);
        } else {
            frames.render(cut, &image);
            runs.release(frames.samples_needed(cut));  // memory flat in the length of the run
            sink->add_recycling(image, k);  // `image` may now be another (spare) frame buffer
        }
        stopped();
        if (params.progress) print_progress(k - first + 1, total, start);
    }
    sink->finish();
    return total;
}

std::int64_t assemble_frames(const std::filesystem::path& folder, double fps,
                             const AnimateParams& params) {
    if (params.format == AnimationFormat::frames)
        throw InvalidInput("--from-frames: the output must be a .gif, .mp4 or .webm");
    const std::vector<std::filesystem::path> files = frame_files(folder);
    const auto n = static_cast<std::int64_t>(files.size());
    // every frame's header before any is decoded: one frame of another size or depth (or a
    // device named like a frame) ends the run before the work, not after it
    const auto describe = [](const io::PngHeader& h) {
        return std::to_string(h.width) + " x " + std::to_string(h.height) + ", " +
               std::to_string(h.bit_depth) + "-bit";
    };
    std::optional<io::PngHeader> first;
    for (const std::filesystem::path& f : files) {
        const io::PngHeader h = io::read_png_header(f);
        if (!first) {
            first = h;
        } else if (h.width != first->width || h.height != first->height ||
                   h.bit_depth != first->bit_depth) {  // RGB and RGBA frames may mix
            throw InvalidInput("--from-frames " + folder.string() + ": " + f.filename().string() +
                               " is " + describe(h) + ", unlike " +
                               files.front().filename().string() + " (" + describe(*first) +
                               "); every frame must match the first");
        }
    }
    std::unique_ptr<FrameSink> sink = make_sink({.output = params.output,
                                                 .format = params.format,
                                                 .fps = fps,
                                                 .frames = n,
                                                 .loop = params.loop,
                                                 .width = 0,
                                                 .height = 0,
                                                 .stop = params.stop});
    for (std::int64_t k = 0; k < n; ++k) {
        sink->add(io::read_png(files[static_cast<std::size_t>(k)]), k);
        params.stop.throw_if_requested(params.output.string() + " was not written");
    }
    sink->finish();
    return n;
}

}  // namespace phasespace::animation

#pragma once
// animation/: a scene's run as video frames. The folder owns the frame plan (which frames, the
// simulated time each shows, the scene as the frames draw it: frame_plan.h), the frame renderer
// (each frame with the pixels of a still, finished orbit pieces drawn once: frame_renderer.h),
// the sinks that write PNG frames, GIFs and videos (sinks.h; video.h, the ffmpeg child), the
// threaded hand-off that lets encoding overlap rendering (pipeline.h), and the loop that joins
// them (this header). It may use the layers before it: core, sim (whose WindowedRecording
// records the runs), analysis, toml, scene, io, text, render, plot and figure (a scene's figure
// and runs); compare, golden, session and app come after it and use it.

#include <csignal>
#include <cstdint>
#include <filesystem>

#include "animation/frame_plan.h"
#include "animation/sinks.h"
#include "core/stop.h"
#include "figure/render.h"
#include "scene/scene.h"
#include "sim/recording.h"

namespace phasespace::animation {

struct AnimateParams {
    std::filesystem::path output;  ///< a folder of frames, or the video file
    AnimationFormat format = AnimationFormat::gif;
    std::int64_t first = 0, last = -1;  ///< 0-based frame range, inclusive; last -1 = the end
    int loop = 0;                       ///< GIF loop count (0 = forever)
    bool progress = false;              ///< a progress line on stderr
    /// asks to stop after the frame in progress
    core::StopToken stop;
};

/// The runs of `scene` (schemes x dt, from its ensemble) as a windowed recording: only what the
/// frames show is recorded, the samples at multiples of sim.every and the frame's last step, as
/// figure::runs_until() cuts them from a run recorded at every step (the same values, bit for
/// bit).
sim::WindowedRecording record_scene(const scene::Scene& scene);

/// Simulates `scene` (an animation_scene) once and renders its frames into params.output,
/// one at a time. Returns the number of frames written; throws Error (exit code 128 + signal)
/// when stopped, leaving no partial file under a final name.
std::int64_t animate_scene(figure::SceneRenderer& renderer, const scene::Scene& scene,
                           const AnimateParams& params);

/// Builds params.output (a GIF or video) from the PNG frames of `folder` (as `animate --format
/// frames` or its shards wrote them) at `fps`. Returns the number of frames.
std::int64_t assemble_frames(const std::filesystem::path& folder, double fps,
                             const AnimateParams& params);

}  // namespace phasespace::animation

#pragma once
// `phasespace animate`: a scene's run as video frames, streamed to PNG files, a GIF or ffmpeg.

#include <csignal>
#include <cstdint>
#include <filesystem>
#include <string>

#include "app/render.h"
#include "scene/scene.h"

namespace phasespace::app {

/// Which frames an animation has and the simulated time each one shows.
struct FramePlan {
    std::int64_t frames = 1;
    double fps = 30;
    double time_scale = 1;
    double run_end = 0;  ///< simulated time of the longest run [s]
    /// Simulated time frame k (0-based) shows: k / fps * time_scale, at most run_end [s].
    double time(std::int64_t k) const;
};

/// The frames of a scene with an [animation] table (scene-format.md, [animation]).
FramePlan plan_frames(const scene::Scene& scene);

/// The scene as `animate` draws it: [animation] defaults when the file has no such table, and
/// the time axis of energy and position panels without x_limits fixed to the whole run.
scene::Scene animation_scene(scene::Scene scene);

enum class AnimationFormat { frames, gif, mp4, webm };

/// The format a path's extension names: .gif, .mp4, .webm, anything else a folder of frames.
AnimationFormat format_of(const std::filesystem::path& output);

struct AnimateParams {
    std::filesystem::path output;  ///< a folder of frames, or the video file
    AnimationFormat format = AnimationFormat::gif;
    std::int64_t first = 0, last = -1;  ///< 0-based frame range, inclusive; last -1 = the end
    int loop = 0;                       ///< GIF loop count (0 = forever)
    bool progress = false;              ///< a progress line on stderr
    /// set asynchronously (a signal handler) to stop after the frame in progress
    const volatile std::sig_atomic_t* stop = nullptr;
};

/// The name of frame k (0-based) of `frames`: frame_00001.png for k = 0, zero-padded to the
/// digits of the frame count (at least 5).
std::string frame_name(std::int64_t k, std::int64_t frames);

/// Simulates `scene` (an animation_scene) once and renders its frames into params.output,
/// one at a time. Returns the number of frames written; throws Error (exit code 128 + signal)
/// when stopped, leaving no partial file under a final name.
std::int64_t animate_scene(SceneRenderer& renderer, const scene::Scene& scene,
                           const AnimateParams& params);

}  // namespace phasespace::app

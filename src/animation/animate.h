#pragma once
// `phasespace animate`: a scene's run as video frames, streamed to PNG files, a GIF or ffmpeg.

#include <csignal>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "figure/render.h"
#include "scene/scene.h"
#include "sim/run.h"

namespace phasespace::animation {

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

/// The energy panels of `scene` without y_limits (and not log_y) given the limits of the whole
/// run, so that they do not move between frames: [0, 1.05 hi], hi the largest E / E_0 of the
/// panel's runs at any step (at least 1.05, at most 3), as a still of the whole run draws them.
scene::Scene with_energy_limits(scene::Scene scene);

/// The runs of an animation's scene stepped forward frame by frame. Only what the frames show is
/// recorded: the samples at multiples of sim.every and the frame's last step, as runs_until()
/// cuts them from a run recorded at every step (the same values, bit for bit), and of those
/// only the ones later frames still read once release() says which.
class StreamedRuns {
  public:
    explicit StreamedRuns(const scene::Scene& scene);
    /// The runs cut at simulated time t [s]; t must not decrease from one call to the next.
    const std::vector<sim::BatchRun>& until(double t);
    /// Lets the recording drop, per run, the samples before first_needed[r] (sample 0 is
    /// always kept): the cut runs then hold a window (sim::BatchRun::first_kept), and their
    /// memory does not grow with the length of the run. Samples go in batches, once as many
    /// can go as stay.
    void release(const std::vector<std::size_t>& first_needed);
    /// Bytes of samples the recording holds (its trajectories' rows).
    std::size_t recorded_bytes() const;

  private:
    struct Run {
        sim::RunParams params;                ///< of the whole run
        sim::Ensemble at_mark;                ///< the state at step `mark`
        std::int64_t mark = 0;                ///< the last recorded multiple of sim.every
        std::int64_t steps = 0;               ///< of the last cut
        std::vector<std::int64_t> nonfinite;  ///< per spring: first non-finite step, or -1
        std::size_t capacity = 0;             ///< rows the trajectory's buffers have room for
    };
    std::vector<Run> runs_;
    std::vector<sim::BatchRun> cut_;
    sim::Trajectory scratch_;
};

/// The frame_N.png files of a folder in frame order; throws InvalidInput when there are none or
/// a number is missing between the first and the last.
std::vector<std::filesystem::path> frame_files(const std::filesystem::path& folder);

/// Builds params.output (a GIF or video) from the PNG frames of `folder` (as `animate --format
/// frames` or its shards wrote them) at `fps`. Returns the number of frames.
std::int64_t assemble_frames(const std::filesystem::path& folder, double fps,
                             const AnimateParams& params);

/// The name of frame k (0-based) of `frames`: frame_00001.png for k = 0, zero-padded to the
/// digits of the frame count (at least 5).
std::string frame_name(std::int64_t k, std::int64_t frames);

/// Simulates `scene` (an animation_scene) once and renders its frames into params.output,
/// one at a time. Returns the number of frames written; throws Error (exit code 128 + signal)
/// when stopped, leaving no partial file under a final name.
std::int64_t animate_scene(figure::SceneRenderer& renderer, const scene::Scene& scene,
                           const AnimateParams& params);

}  // namespace phasespace::animation

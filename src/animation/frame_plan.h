#pragma once
// Which frames an animation has, the simulated time each shows, the scene as the frames draw it
// (axes fixed to the whole run), and the names of frame files.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "io/png.h"
#include "scene/scene.h"

namespace phasespace::animation {

/// Which frames an animation has and the simulated time each one shows.
struct FramePlan {
    std::int64_t frames = 1;
    double fps = 30;
    double time_scale = 1;
    double run_end = 0;  ///< simulated time of the longest run [s]
    /// Simulated time frame k (0-based) shows: k time_scale / fps (the double nearest to it when
    /// k time_scale is exact), at most run_end [s]; the frame's label "t = ... s" is this.
    double time(std::int64_t k) const;
};

/// The frames of a scene with an [animation] table (scene-format.md, [animation]).
FramePlan plan_frames(const scene::Scene& scene);

/// The scene as `animate` draws it: [animation] defaults when the file has no such table, and
/// the time axis of energy and position panels without x_limits fixed to the whole run.
scene::Scene animation_scene(scene::Scene scene);

/// The energy panels of `scene` without y_limits (and not log_y) given the limits of the whole
/// run, so that they do not move between frames: [0, 1.05 hi], hi the largest E / E_0 of the
/// panel's runs at any step (at least 1.05, at most 3), as a still of the whole run draws them.
scene::Scene with_energy_limits(scene::Scene scene);

/// The name of frame k (0-based) of `frames`: frame_00001.png for k = 0, zero-padded to the
/// digits of the frame count (at least 5).
std::string frame_name(std::int64_t k, std::int64_t frames);

/// How a frame file is encoded (`--format frames`, serve's scrubber): opaque frames as RGB (a
/// quarter less to deflate, the same pixels), deflated by the run encoder (io/run_deflate.h: at
/// 1080p several times faster than libdeflate's fastest level, the same pixels in larger files).
inline constexpr io::PngOptions kFramePng{.rgb_when_opaque = true, .run_deflate = true};

/// The frame_N.png files of a folder in frame order; throws InvalidInput when there are none or
/// a number is missing between the first and the last.
std::vector<std::filesystem::path> frame_files(const std::filesystem::path& folder);

}  // namespace phasespace::animation

#pragma once
// The frames of an animation whose runs stream (figure::density_streams: only density panels
// read them), in any order, without a trajectory: the one streamed path behind `animate`, the
// golden run's frames, and the server's scrubber and player.

#include <cstdint>
#include <memory>
#include <optional>

#include "animation/frame_plan.h"
#include "animation/frame_renderer.h"
#include "figure/density_stream.h"
#include "figure/render.h"
#include "io/image.h"
#include "scene/scene.h"

namespace phasespace::animation {

/// An animation's runs stepped from frame time to frame time (figure::DensityStream) and its
/// frames drawn from them. A frame after the last one drawn steps on from it; one before it
/// steps again from the start (the stream keeps one state: its current one).
class StreamedFrames {
  public:
    /// `scene`: an animation_scene (with_energy_limits applied, as animate_scene renders it)
    /// whose runs stream; it must outlive this. `options` as the stream takes them (a stop
    /// request ends a frame's stepping between tiles of springs).
    explicit StreamedFrames(const scene::Scene& scene, figure::StreamOptions options = {});

    /// The frame plan of the scene.
    const FramePlan& plan() const { return plan_; }
    /// The frame the runs stand at (0-based), -1 before the first render.
    std::int64_t frame() const { return frame_; }

    /// Renders frame `k` (0-based, below plan().frames) with `renderer` into `image`: the
    /// pixels `animate` gives that frame. Throws core::Interrupted as the stream does, and the
    /// next render steps from the start.
    void render(figure::SceneRenderer& renderer, std::int64_t k, io::Image& image);

  private:
    const scene::Scene& scene_;
    figure::StreamOptions options_;
    FramePlan plan_;
    std::unique_ptr<figure::DensityStream> stream_;
    std::int64_t frame_ = -1;
    figure::SceneRenderer* renderer_ = nullptr;  ///< frames_'s
    std::optional<FrameRenderer> frames_;
};

}  // namespace phasespace::animation

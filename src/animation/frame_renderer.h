#pragma once
// The frames of an animation rendered one after the other, with the pixels a still of the same
// runs has, drawing what earlier frames drew only once.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "figure/render.h"
#include "io/image.h"
#include "plot/theme.h"
#include "scene/scene.h"
#include "sim/run.h"

namespace phasespace::animation {

/// Renders an animation's frames with the pixels SceneRenderer::render gives each, keeping the
/// finished pieces of growing orbits (plot::Series::chunk) in a canvas layer so that they are
/// drawn once: a frame draws only the newest pieces, its markers, labels and frames.
class FrameRenderer {
  public:
    /// `scene` (an animation_scene) must outlive the renderer.
    FrameRenderer(figure::SceneRenderer& renderer, const scene::Scene& scene);

    /// Renders the frame of `runs` into `image`; without an image only brings the layer up to
    /// that frame (a shard's frames before its first: the layer then holds what a full run's
    /// holds, and the samples behind it can go).
    void render(const std::vector<sim::BatchRun>& runs, io::Image* image);

    /// Per run of `runs` (those just rendered), the first sample a later frame reads.
    std::vector<std::size_t> samples_needed(const std::vector<sim::BatchRun>& runs) const;

  private:
    figure::SceneRenderer& renderer_;
    const scene::Scene& scene_;
    plot::Theme theme_;
    std::uint64_t under_hash_ = 0;
    int layer_pieces_ = -1;  ///< finished pieces in the layer; -1 = no layer yet
};

}  // namespace phasespace::animation

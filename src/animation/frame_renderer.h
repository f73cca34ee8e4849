#pragma once
// The frames of an animation rendered one after the other, with the pixels a still of the same
// runs has, drawing what earlier frames drew only once.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "figure/density_stream.h"
#include "figure/render.h"
#include "io/image.h"
#include "plot/theme.h"
#include "render/canvas.h"
#include "scene/scene.h"
#include "sim/run.h"

namespace phasespace::animation {

/// Renders an animation's frames with the pixels SceneRenderer::render gives each, keeping the
/// finished pieces of growing orbits (plot::Series::chunk) in a canvas layer so that they are
/// drawn once: a frame draws only the newest pieces, its markers, labels and frames, restores
/// the layer and reads back only the rectangle those (and the last frame's) draws reach.
class FrameRenderer {
  public:
    /// `scene` (an animation_scene) must outlive the renderer.
    FrameRenderer(figure::SceneRenderer& renderer, const scene::Scene& scene);

    /// Renders the frame of `runs` into `image`; without an image only brings the layer up to
    /// that frame (a shard's frames before its first: the layer then holds what a full run's
    /// holds, and the samples behind it can go).
    /// With `density`, runs are that stream's and its counts go into the density panels.
    void render(const std::vector<sim::BatchRun>& runs, io::Image* image,
                figure::DensityStream* density = nullptr);

    /// Per run of `runs` (those just rendered), the first sample a later frame reads.
    std::vector<std::size_t> samples_needed(const std::vector<sim::BatchRun>& runs) const;

  private:
    figure::SceneRenderer& renderer_;
    const scene::Scene& scene_;
    plot::Theme theme_;
    std::uint64_t under_hash_ = 0;
    int layer_pieces_ = -1;  ///< finished pieces in the layer; -1 = no layer yet
    /// The last frame read back whole or in part: each frame restores the layer and reads back
    /// only where the last frame's and its own draws reach (the rest is the layer's pixels in
    /// the framebuffer and in this image), then copies the image out.
    io::Image frame_;
    bool frame_valid_ = false;              ///< frame_ holds the framebuffer's pixels as last drawn
    std::vector<render::PixelRect> drawn_;  ///< where the framebuffer differs from the layer
    std::uint64_t canvas_draws_ = 0;  ///< the canvas's draws_done() after this renderer's draw
};

}  // namespace phasespace::animation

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

    /// As render() into an image of the renderer's own, without the copy: the frame, valid
    /// until the next call, and in `changed` rectangles outside which it has the pixels of the
    /// frame the last render_changes() gave (the whole frame after another call or none).
    const io::Image& render_changes(const std::vector<sim::BatchRun>& runs,
                                    std::vector<render::PixelRect>& changed,
                                    figure::DensityStream* density = nullptr);

    /// Per run of `runs` (those just rendered), the first sample a later frame reads.
    std::vector<std::size_t> samples_needed(const std::vector<sim::BatchRun>& runs) const;

  private:
    /// render()'s work: the frame into frame_ (with `read`) and in `changed` where frame_ now
    /// differs from what it held; false when it drew into `image` itself (a figure without
    /// pieces: frame_ then no longer holds a frame).
    bool draw(const std::vector<sim::BatchRun>& runs, bool read, io::Image* image,
              std::vector<render::PixelRect>& changed, figure::DensityStream* density);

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
    /// The framebuffer is the layer with the draws of top_ over it, everywhere: a frame then
    /// draws anew only where its draws over the layer differ from those (and the layer changed).
    bool top_valid_ = false;
    std::vector<render::DrawPrint> top_;
    bool changes_valid_ = false;      ///< frame_ is the frame render_changes() gave last
    std::uint64_t canvas_draws_ = 0;  ///< the canvas's draws_done() after this renderer's draw
};

}  // namespace phasespace::animation

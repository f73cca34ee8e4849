#pragma once
// Rendering scenes to PNG: shared by `render` and `demo`.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/image.h"
#include "plot/figure.h"
#include "render/backend.h"
#include "render/canvas.h"
#include "scene/scene.h"
#include "sim/run.h"

namespace phasespace::app {

/// Renders scenes one after the other, keeping one Canvas (context, shaders) for all.
class SceneRenderer {
  public:
    SceneRenderer(render::Backend backend) : backend_(backend) {}

    /// The image of `scene`.
    io::Image render(const scene::Scene& scene);
    /// The image of `scene` drawn from `runs` (as simulate_scene or runs_until give them).
    io::Image render(const scene::Scene& scene, const std::vector<sim::BatchRun>& runs);
    /// Where the panels of the last render() went (logical px).
    const plot::FigureLayout& last_layout() const { return layout_; }
    /// The canvas for `scene`'s size, scale and samples (kept while they stay the same).
    render::Canvas& canvas_for(const scene::Scene& scene);

  private:
    render::Backend backend_;
    std::optional<render::Canvas> canvas_;
    plot::FigureLayout layout_;
    float scale_ = 0;
    int samples_ = 0;
};

/// Where a scene's PNG goes: `output` names a file when it ends in .png and there is one
/// scene, else a folder that receives figure.output (or the scene file's stem + ".png").
std::filesystem::path output_path(const scene::Scene& scene, const std::filesystem::path& output,
                                  bool single);

}  // namespace phasespace::app

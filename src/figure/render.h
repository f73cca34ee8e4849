#pragma once
// Rendering scenes to PNG: shared by `render` and `demo`.

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "figure/density_stream.h"
#include "io/image.h"
#include "plot/figure.h"
#include "render/backend.h"
#include "render/canvas.h"
#include "render/vector.h"
#include "scene/scene.h"
#include "sim/run.h"
#include "text/font.h"

namespace phasespace::figure {

/// Files that replace what the binary embeds.
struct RenderOverrides {
    std::filesystem::path font;        ///< a TrueType font; empty: the embedded DejaVu Sans
    std::filesystem::path shader_dir;  ///< GLSL sources; empty: $PHASESPACE_SHADER_DIR, else
                                       ///< the shaders embedded in the binary
};

/// Renders scenes one after the other, keeping one Canvas (context, shaders) for all.
class SceneRenderer {
  public:
    /// Loads the override font now (throws Error naming the file); the shaders are compiled at
    /// the first render (throws Error naming the shader file).
    explicit SceneRenderer(render::Backend backend, RenderOverrides overrides = {});

    /// Re-reads the font now and the shaders at the next render: for when they changed on
    /// disk. Throws as the constructor does, keeping the font it had.
    void reload();

    /// The image of `scene`: streamed when density_streams(scene) (figure/density_stream.h: no
    /// trajectory is recorded; the same pixels; `streamed` says how it stops), else drawn from
    /// simulate_scene's runs.
    io::Image render(const scene::Scene& scene, const StreamOptions& streamed = {});
    /// The image of `scene` drawn from `runs` (as simulate_scene or runs_until give them).
    io::Image render(const scene::Scene& scene, const std::vector<sim::BatchRun>& runs);
    /// The image of `figure` (built from `scene`'s runs and changed by the caller: density
    /// counts from elsewhere) at `scene`'s size, theme and samples.
    io::Image render_figure(const scene::Scene& scene, const plot::Figure& figure);
    /// Draws `scene` from `runs` as the next page of `document` (page_size_pt's size), through
    /// a recording canvas (no GL context).
    render::VectorPageStats render_page(const scene::Scene& scene,
                                        const std::vector<sim::BatchRun>& runs,
                                        render::VectorDocument& document);
    /// As render_page() of simulate_scene's runs, streamed when density_streams(scene).
    render::VectorPageStats render_page(const scene::Scene& scene, render::VectorDocument& document,
                                        const StreamOptions& streamed = {});
    /// Where the panels of the last render() went (logical px).
    const plot::FigureLayout& last_layout() const { return layout_; }
    /// The canvas for `scene`'s size, scale and samples (kept while they stay the same).
    render::Canvas& canvas_for(const scene::Scene& scene);

  private:
    /// The recording canvas for `scene`'s size and scale.
    render::Canvas& recorder_for(const scene::Scene& scene);
    /// Draws `figure` as the next page of `document`.
    render::VectorPageStats page_of(const scene::Scene& scene, const plot::Figure& figure,
                                    render::VectorDocument& document);

    render::Backend backend_;
    RenderOverrides overrides_;
    std::optional<text::Font> font_;  ///< the override font, when there is one
    std::optional<render::Canvas> canvas_;
    std::optional<render::Canvas> recorder_;  ///< render_page's
    plot::FigureLayout layout_;
    float scale_ = 0;
    int samples_ = 0;
};

/// The RenderParams::cpu_lines_min_segments a scene is drawn with: 0 (every opaque solid line
/// on the CPU line path) when it draws 200 orbits or more (springs x schemes x dt values),
/// else -1 (GL only).
int cpu_lines_min_segments(const scene::Scene& scene);

/// A vector page's size in points: figure.size, else width x height logical px at 0.75 pt each
/// (96 px per inch).
std::array<double, 2> page_size_pt(const scene::Scene& scene);

/// The format a file name's extension names (.png, .pdf, .svg); none for another.
std::optional<scene::Format> format_of(const std::filesystem::path& path);

/// The extension of `format` (".png", ".pdf", ".svg").
std::string extension_of(scene::Format format);

/// Where a scene's figure goes: `output` names a file when there is one scene and it ends in
/// .png, .pdf or .svg or is a device or pipe (/dev/stdout), else a folder that receives
/// figure.output (or the scene file's stem + the extension of `format`, else of figure.format,
/// else ".png").
std::filesystem::path output_path(const scene::Scene& scene, const std::filesystem::path& output,
                                  bool single, std::optional<scene::Format> format = std::nullopt);

/// The format a scene's figure is written in: `forced` (--format), else the extension of
/// `dest`, else figure.format, else PNG.
scene::Format output_format(const scene::Scene& scene, const std::filesystem::path& dest,
                            std::optional<scene::Format> forced = std::nullopt);

/// The vector settings of the figures written now: the creation date from $SOURCE_DATE_EPOCH
/// when it is set (seconds since 1970, else a usage error naming it), else none.
render::VectorParams vector_params(scene::Format format);

}  // namespace phasespace::figure

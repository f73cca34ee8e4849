#pragma once
// The render layer: offscreen OpenGL 4.5 core drawing into images. It owns the GL contexts
// (OSMesa, EGL: backend.h, gl_context.h) and their loader (gl_loader.h), RAII GL objects
// (gl_objects.h), the shaders (shader_library.h, canvas_programs.h), the polyline
// preparation stages (path.h), what a frame records (draw_list.h), the saved layer (layer.h),
// the CPU path for large batches of lines (cpu_lines.h) and, over all of them, the Canvas
// below. It may use core, io (Image) and text (fonts and layout) and nothing above them: it
// knows 2D draws in pixels, not springs, plots or scenes.
//
// Canvas: collects 2D draws (polylines, markers, rectangles, polygons, text) in pixel units
// (origin top-left, y down), renders them in one pass into its own framebuffer and reads the
// result back as an io::Image with straight alpha. The GL context, shaders and buffers live
// as long as the Canvas: clear(), draw, render(), frame after frame.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "io/image.h"
#include "render/backend.h"
#include "render/gl_context.h"
#include "text/font.h"

namespace phasespace::render {

/// A colour with straight (not premultiplied) alpha, components in [0, 1].
using Color = glm::vec4;

/// `c` as the bytes the canvas draws it with: each component clamped to [0, 1] and rounded to
/// the nearest of 255 levels.
io::Rgba8 to_rgba8(Color c);

/// What to render into and with what.
struct RenderParams {
    int width = 1024;  ///< logical width, px (the image is width * scale pixels wide)
    int height = 768;  ///< logical height, px
    float scale = 1;   ///< output pixels per logical pixel (2, 3 for high-resolution output)
    int samples = 1;   ///< 1 (analytic antialiasing only) or 4 (plus 4x MSAA)
    /// Polyline vertices whose removal moves the line by at most this much (output px) and
    /// changes no colour by more than one level are dropped; 0 keeps every vertex that is at
    /// least half a pixel from the previous one. The default, 1/9 px, is matplotlib's
    /// `path.simplify_threshold`: the same trade of exactness for speed as its figures make.
    float simplify_tolerance = 1.0f / 9.0f;
    /// Runs of consecutive opaque solid polylines (no dashes, round caps) with at least this
    /// many segments in all are drawn on the CPU (render/cpu_lines.h: the same geometry and
    /// coverage, blended in draw order into the frame), without MSAA only; fewer go to GL,
    /// whose cost per segment on llvmpipe is then below the CPU path's fixed cost of reading
    /// the frame back and uploading it (tests/benchmarks/render_bench.cpp measures both). The two
    /// round their blending differently: a level at a pixel per line over it, at most. 0: always
    /// the CPU path; negative: never.
    int cpu_lines_min_segments = 16384;
    Backend backend = Backend::auto_;
    /// No GL context: the canvas only records its draws (draw_list()) for a back end that
    /// is not GL (render/vector.h); draw() and render() throw.
    bool record_only = false;
    std::filesystem::path shader_dir;  ///< shader override; empty: $PHASESPACE_SHADER_DIR,
                                       ///< else the shaders embedded in the binary
};

/// The ends of an open polyline: a half disc, none (ends at the end point), or a half square.
enum class LineCap { round, butt, square };

/// How a polyline is stroked; lengths in logical px.
struct LineStyle {
    float width = 1;
    Color color{0, 0, 0, 1};       ///< used when no per-vertex colours are given
    float dash = 0;                ///< dash length along the arc; with gap > 0 the line is dashed
    float gap = 0;                 ///< gap length between dashes (0: solid)
    LineCap cap = LineCap::round;  ///< joins are always round
};

enum class MarkerShape { disc, square, diamond, plus, cross };

/// How a marker is drawn; lengths in logical px.
struct MarkerStyle {
    MarkerShape shape = MarkerShape::disc;
    float size = 6;  ///< diameter / side length
    Color fill{0, 0, 0, 1};
    Color outline{0, 0, 0, 0};
    float outline_width = 0;  ///< centred on the shape's edge
};

/// Whether a vector back end draws a region (Canvas::begin_region) as an embedded image:
/// automatic (when it has more segments than the back end's threshold), always or never.
enum class RegionRaster { automatic, always, never };

class DrawList;

/// A rectangle of output pixels [x0, x1) x [y0, y1), origin top-left, y down.
struct PixelRect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool empty() const { return x1 <= x0 || y1 <= y0; }
    /// The smallest rectangle holding both (an empty one adds nothing).
    PixelRect united(const PixelRect& o) const {
        if (empty()) return o;
        if (o.empty()) return *this;
        return {std::min(x0, o.x0), std::min(y0, o.y0), std::max(x1, o.x1), std::max(y1, o.y1)};
    }
    bool operator==(const PixelRect&) const = default;
};

/// `rects` without the empty ones, the two whose union grows the least merged while that
/// growth is at most 32 x 32 px or they are more than `at_most`: rectangles that together hold
/// every pixel the given ones hold (Canvas::draws_rects, the passes of a frame's changes).
std::vector<PixelRect> merge_rects(std::vector<PixelRect> rects,
                                   std::size_t at_most = static_cast<std::size_t>(-1));

/// One draw as a later frame compares it (Canvas::draw_prints): a hash of what it draws and
/// the pixels it can reach.
struct DrawPrint {
    std::uint64_t hash = 0;  ///< its kind, colour, variant and vertices (not their place)
    PixelRect reach;         ///< as draws_rects() reckons a draw's bounds
    bool operator==(const DrawPrint&) const = default;
};

class Canvas {
  public:
    /// Creates the context (throws Error with the backend's message), compiles the shaders
    /// (throws Error naming the shader file) and the framebuffer of the requested size.
    explicit Canvas(const RenderParams& params = {});
    ~Canvas();
    Canvas(Canvas&&) noexcept;
    Canvas& operator=(Canvas&&) noexcept;

    /// Output size in pixels (logical size times scale).
    int width() const;
    int height() const;
    float scale() const;
    int samples() const;
    /// Changes the logical size; the framebuffer is re-created at the next render.
    void resize(int width, int height);
    /// Changes RenderParams::cpu_lines_min_segments from the next render on.
    void set_cpu_lines_min_segments(int segments);

    /// The context, e.g. for its info().
    GlContext& context();

    /// Starts a new frame: drops all draws, the background becomes `background`.
    void clear(Color background);
    /// Room for `points` more polyline points (a hint: a figure of a million points grows its
    /// arrays once instead of copying them at each doubling).
    void reserve_line_points(std::size_t points);

    /// A polyline in one colour; points closer than half an output pixel are merged and
    /// non-finite points split the line.
    void polyline(std::span<const glm::vec2> points, const LineStyle& style);
    /// A polyline with one colour per point (ramps, fading trails); style.color is unused.
    void polyline(std::span<const glm::vec2> points, std::span<const Color> colors,
                  const LineStyle& style);
    /// A straight line from a to b (round caps).
    void line(glm::vec2 a, glm::vec2 b, const LineStyle& style);
    /// One marker centred on `center`.
    void marker(glm::vec2 center, const MarkerStyle& style);
    /// The same marker at every centre.
    void markers(std::span<const glm::vec2> centers, const MarkerStyle& style);
    /// An axis-aligned rectangle from `min` to `max` (top-left, bottom-right), filled and/or
    /// with an outline centred on its edge.
    void rect(glm::vec2 min, glm::vec2 max, Color fill, Color outline = {0, 0, 0, 0},
              float outline_width = 0);
    /// A filled polygon (convex or not, even-odd rule), antialiased edges, optional outline.
    void polygon(std::span<const glm::vec2> points, Color fill,
                 const std::optional<LineStyle>& outline = std::nullopt);

    /// An image of width x height pixels (straight alpha) stretched over `min` .. `max` (logical
    /// px) and blended over what is below, unfiltered: each output pixel takes the pixel under
    /// its centre, so an image of the rectangle's size in output pixels, at whole output pixels,
    /// lands pixel for pixel (a density's counts, colour-mapped). Returns the pixels to fill, rows
    /// from the top; they are indeterminate until written and the canvas's until clear(). Their
    /// memory is reused frame after frame when the size stays.
    io::Image& image(glm::vec2 min, glm::vec2 max, int width, int height);

    /// Marks the draws from now on, until end_region(), as the content of the plot rectangle
    /// min .. max (logical px): a vector back end may draw them as one image (`raster`).
    void begin_region(glm::vec2 min, glm::vec2 max, RegionRaster raster = RegionRaster::automatic);
    void end_region();
    /// The draws recorded since clear(), for other back ends (render/vector.h).
    const DrawList& draw_list() const;

    /// The font text() uses; until one is set, the embedded DejaVu Sans (loaded on first use).
    void set_font(const text::Font& font);
    /// The font text() uses (the default is loaded here if none was set), for measuring.
    const text::Font& font();
    /// Text (the markup of font.h) anchored at `anchor`, size and position in logical px,
    /// antialiased from the font's signed-distance-field atlas.
    void text(std::string_view markup, glm::vec2 anchor, const text::TextStyle& style, Color color);

    /// Renders the frame's draws; the image has width() x height() pixels, rows top-down.
    io::Image render();
    /// As render(), into `image` (re-allocated only if its size differs).
    void render_into(io::Image& image);

    /// The two halves of render_into(), for timing: draw() uploads and draws the frame and
    /// waits for GL to finish; read_into() resolves MSAA and reads the pixels back.
    void draw();
    void read_into(io::Image& image);

    /// Keeps a copy of the framebuffer as the last draw() left it (colour, depth, stencil): a
    /// layer later frames continue from, so what does not change is drawn once.
    void save_layer();
    /// As save_layer(), copying only `rects` (the rest of the layer stays as it was saved).
    void save_layer(std::span<const PixelRect> rects);
    /// As draw(), but the frame starts from the saved layer instead of the background: the
    /// pixels are those of one draw() of the layer's draws followed by this frame's.
    void draw_over_layer();
    /// As draw_over_layer(), restoring only `restore` of the layer: the rest of the framebuffer
    /// keeps what the last draw left there, which must be the layer's pixels wherever this
    /// frame's draws (draws_bounds()) do not reach.
    void draw_over_layer(std::span<const PixelRect> restore);
    /// As draw_over_layer(rects), touching only pixels in `rects`: per rectangle, the layer
    /// there and the draws over it (scissored), so that they may overlap; the rest of the
    /// framebuffer keeps what it holds. Returns false, drawing nothing, when a draw would take
    /// the CPU line path (RenderParams::cpu_lines_min_segments), which rewrites every pixel.
    bool draw_within(std::span<const PixelRect> rects);
    /// Per draw recorded since clear(), in order, its print: two frames' draws with the same
    /// print draw the same pixels over the same ground.
    std::vector<DrawPrint> draw_prints() const;
    /// A rectangle holding every pixel the draws recorded since clear() can touch (their
    /// vertices, line widths, miter joins and antialiasing margins), within the canvas.
    PixelRect draws_bounds() const;
    /// Rectangles that together hold every pixel the draws can touch: each draw's bounds, those
    /// close together merged (markers in three panels stay three small rectangles).
    std::vector<PixelRect> draws_rects() const;
    /// How many frames this canvas has drawn (draw(), draw_over_layer(), render...): a caller
    /// that keeps the framebuffer's pixels between its frames tells whether another drew.
    std::uint64_t draws_done() const;
    /// As read_into(), reading back only `rect`: `image` must be the canvas's size; its pixels
    /// outside `rect` are left as they are.
    void read_rects_into(io::Image& image, std::span<const PixelRect> rects);
    /// Whether a layer is saved (none after a resize or a change of size).
    bool has_layer() const;
    /// A hash of the draws recorded since clear() (their vertices and kinds), to tell whether
    /// a frame's draws are those a layer was made of.
    std::uint64_t draws_hash() const;

    /// Segments the last render() drew (after merging close points), for benchmarks.
    std::size_t segment_count() const;
    /// Of those, the segments drawn by the CPU line path (RenderParams::cpu_lines_min_segments).
    std::size_t cpu_segment_count() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace phasespace::render

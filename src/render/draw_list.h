#pragma once
// Internal: what a Canvas records between clear() and render(). The draws of a frame, in
// order, as ranges of three vertex arrays laid out as the GL shaders read them (lines and
// polygons, markers, text), in output pixels. No GL here: the Canvas uploads the arrays and
// walks the commands.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>

#include "io/image.h"
#include "render/canvas.h"
#include "render/cpu_lines.h"
#include "text/font.h"

namespace phasespace::render {

/// Straight-alpha colour packed as RGBA8 (r in the lowest byte), as the shaders read it.
std::uint32_t pack(Color c);

struct MarkerVertex {
    glm::vec2 center;
    glm::vec2 half;
    std::uint32_t fill;
    std::uint32_t outline;
    float outline_width;
    float shape;
};
static_assert(sizeof(MarkerVertex) == 32);

struct TextVertex {
    glm::vec2 pos;
    glm::vec2 uv;
    std::uint32_t color;
    float px_per_unit;
};
static_assert(sizeof(TextVertex) == 24);

/// A text as it was asked for (output px, the style's size scaled), for back ends that draw the
/// font's outlines rather than the atlas quads (render/vector.h).
struct TextRun {
    std::string markup;
    glm::vec2 anchor{0};
    text::TextStyle style;
    Color color{0, 0, 0, 1};
};

/// A stretch of commands [first, last) that drew the content of one plot rectangle (min, max,
/// output px), for back ends that may draw it as an image (Canvas::begin_region).
struct Region {
    int first = 0, last = 0;
    glm::vec2 min{0}, max{0};
    RegionRaster raster = RegionRaster::automatic;
};

enum class DrawKind { lines, translucent_lines, markers, polygon, text, image };

/// One recorded draw: a range of the vertex array of its kind (an image: its index in
/// DrawList::images(), count 1).
struct DrawCommand {
    DrawKind kind;
    int first;
    int count;
    Color color{};         // polygon fill
    glm::vec2 lo{}, hi{};  // polygon bounding box; image rectangle; output px
    bool solid = false;    // lines: no dashes, round caps (drawn by the lean shader variant)
};

class DrawList {
  public:
    /// `scale`: output px per logical px; `simplify_tolerance`: RenderParams'.
    DrawList(float scale, float simplify_tolerance)
        : scale_(scale), simplify_tolerance_(simplify_tolerance) {}

    /// Drops every draw; the frame's background becomes `background`.
    void clear(Color background);
    /// Room for `points` more polyline points (each run adds its two adjacency copies).
    void reserve_line_points(std::size_t points);

    /// A polyline (path.h's stages, then a line strip with adjacency: its end points repeated,
    /// which marks the caps); `colors` empty: `uniform_color` throughout.
    void add_polyline(std::span<const glm::vec2> points, std::span<const Color> colors,
                      Color uniform_color, const LineStyle& style);
    void add_marker(glm::vec2 center, glm::vec2 half, MarkerShape shape, Color fill, Color outline,
                    float outline_width);
    /// The fan of the finite points, the closed outline as a strip with adjacency, and a cover
    /// quad past the bounding box.
    void add_polygon(std::span<const glm::vec2> points, Color fill);
    void add_text(const text::Font& font, std::string_view markup, glm::vec2 anchor,
                  const text::TextStyle& style, Color color);
    /// An image of width x height pixels stretched over min .. max (logical px), sampled
    /// unfiltered (Canvas::image); returns its pixels to fill. The images' memory is kept from
    /// frame to frame: an image of the size the same command had last frame is not allocated.
    io::Image& add_image(glm::vec2 min, glm::vec2 max, int width, int height);

    /// Marks the commands from now on as drawn in the rectangle min .. max (logical px) until
    /// end_region().
    void begin_region(glm::vec2 min, glm::vec2 max, RegionRaster raster);
    void end_region();

    /// A rectangle holding every output pixel the draws can touch, within width x height: each
    /// vertex with the reach of what is drawn around it (a line's miter joins reach 1.5 x its
    /// half width plus `aa_margin`; markers their half size and outline), plus 2 px.
    PixelRect bounds(int width, int height, float aa_margin) const;
    /// bounds() per draw command, merged while two rectangles' union is not much larger than
    /// the two (at most 64 commands are kept apart; more give bounds() alone).
    std::vector<PixelRect> rects(int width, int height, float aa_margin) const;

    /// Each command's print (Canvas::draw_prints): a hash of its kind, count, colour, box,
    /// variant and what it draws (its vertices, not where they lie in the arrays; an image's
    /// pixels), and its reach as rects() reckons a command's.
    std::vector<DrawPrint> prints(int width, int height, float aa_margin) const;

    /// FNV-1a over the background, the vertices and the commands.
    std::uint64_t hash() const;

    Color background() const { return background_; }
    const std::vector<LineVertex>& line_vertices() const { return line_vertices_; }
    const std::vector<MarkerVertex>& marker_vertices() const { return marker_vertices_; }
    const std::vector<TextVertex>& text_vertices() const { return text_vertices_; }
    const std::vector<DrawCommand>& commands() const { return commands_; }
    /// The texts, one per text command, in command order.
    const std::vector<TextRun>& text_runs() const { return text_runs_; }
    const std::vector<Region>& regions() const { return regions_; }
    /// The images, one per image command, by DrawCommand::first.
    std::span<const io::Image> images() const { return {images_.data(), images_used_}; }

  private:
    void add_run(std::span<const glm::vec2> points, std::span<const Color> colors,
                 Color uniform_color, glm::vec4 line_style);

    float scale_;
    float simplify_tolerance_;
    Color background_{0, 0, 0, 0};
    std::vector<LineVertex> line_vertices_;
    std::vector<MarkerVertex> marker_vertices_;
    std::vector<TextVertex> text_vertices_;
    std::vector<DrawCommand> commands_;
    std::vector<TextRun> text_runs_;
    std::vector<Region> regions_;
    std::vector<io::Image> images_;  // the first images_used_ are this frame's
    std::size_t images_used_ = 0;
};

}  // namespace phasespace::render

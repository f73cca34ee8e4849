#pragma once
// The plot layer owns figures as data (panels of series, markers, fills, arrows and notes), their
// layout (grid, ticks, legend placement, clipping) and the Canvas draws that make them, with
// the theme's palette by registry colour slot. It may use core, text and render; it knows
// nothing of springs, schemes or scenes (figure/ turns those into plots).
//
// A figure as data series in panels, and the layout that turns it into Canvas draws: axes with
// nice ticks, labels, legends, clipping to the panel, small multiples in a grid.

#include <cstdint>
#include <glm/vec2.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "plot/colormap.h"
#include "plot/theme.h"
#include "render/canvas.h"
#include "text/font.h"

namespace phasespace::plot {

/// A curve in data coordinates. Non-finite points break it.
struct Series {
    std::vector<glm::dvec2> points;
    std::vector<Color> colors;  ///< per point (a ramp or a fading trail); empty = `color`
    Color color{0, 0, 0, 1};
    float width = 3;          ///< logical px
    float dash = 0, gap = 0;  ///< dashed when gap > 0 (logical px)
    std::string label;        ///< legend entry; empty = none
    /// >= 0: piece `chunk` of a curve that grows frame by frame in an animation. A figure with
    /// such pieces is drawn in three passes: every panel's content but the pieces and what is
    /// drawn after them (the under pass), then the pieces in chunk order across all panels,
    /// then the rest (the over pass); an animation keeps the finished pieces in a layer.
    int chunk = -1;
    /// A reference line (axes through the origin, a zero line), not data: a legend may cover it.
    bool guide = false;
};

/// Markers at data points.
struct Markers {
    std::vector<glm::dvec2> points;
    render::MarkerStyle style;
    std::string label;  ///< legend entry; empty = none
};

/// A filled region in data coordinates (convex or not).
struct Fill {
    std::vector<glm::dvec2> polygon;
    Color fill{0, 0, 0, 0.2f};
    std::optional<render::LineStyle> outline;
};

/// An arrow in data coordinates, head at `to`.
struct Arrow {
    glm::dvec2 from, to;
    Color color{0, 0, 0, 1};
    float width = 2;  ///< logical px
    float head = 12;  ///< head length, logical px
};

/// Text placed in the panel: `at` in panel fractions (0, 0) top-left .. (1, 1) bottom-right,
/// or in data coordinates when `in_data` is set.
struct Note {
    std::string text;  ///< markup
    glm::dvec2 at{0.03, 0.05};
    bool in_data = false;
    text::HAlign halign = text::HAlign::left;
    text::VAlign valign = text::VAlign::top;
    std::optional<Color> color;  ///< default: the theme's text colour
    float size = 0;              ///< 0 = theme's annotation size
};

struct Axis {
    std::string label;                                ///< markup
    std::optional<std::pair<double, double>> limits;  ///< fixed; none = from the data
    bool log = false;
    /// The limits are the user's: Panel::aspect never widens this axis (fit_aspect).
    bool exact = false;
};

/// The counts of a Density in its panel: one bin per output pixel of the plot rectangle.
struct DensityGrid {
    int x0 = 0, y0 = 0;                 ///< output pixel of bin (0, 0) (top-left)
    int width = 0, height = 0;          ///< bins
    std::vector<std::uint32_t> counts;  ///< row-major, top row first
    std::uint32_t max_count = 0;
    std::uint64_t total = 0;  ///< the points inside the plot rectangle
};

/// Points binned per output pixel of the plot rectangle (a million springs' states), drawn
/// through the theme's map_color; the panel's colour bar then shows the counts. Only the counts are
/// kept while drawing: memory is that of the points and one count per pixel.
struct Density {
    std::vector<glm::dvec2> points;  ///< data coordinates; non-finite points are skipped
    bool log = true;                 ///< colour by log(count) / log(max), else count / max
    /// Counts binned elsewhere (the summed shards of a run, `render --density-from`, a streamed
    /// run's: figure/density_stream.h): drawn instead of binning `points`; they must have the
    /// panel's bins (x0, y0, width, height; Error otherwise), and their total and most in a
    /// pixel are taken from the counts.
    std::optional<DensityGrid> counts;
};

enum class Corner { top_right, top_left, bottom_right, bottom_left };

/// The most of a panel's data (curve length in 2 px samples, and markers, inside the plot
/// rectangle) a legend inside the axes may hide; beyond it a moving legend goes below the axes
/// (unless it would take more than 35 % of the plot's height there: a small figure).
inline constexpr double kLegendInsideShare = 0.01;

struct Panel {
    std::string title;  ///< markup
    Axis x, y;
    /// When set: one unit of x spans as many pixels as `aspect` units of y (a phase portrait
    /// with aspect = omega shows the exact orbit as a circle). An axis that is not `exact` is
    /// widened for it; when that is not enough (both axes exact, or the free axis would have to
    /// shrink) the plot rectangle is narrowed instead, centred in its cell.
    std::optional<double> aspect;
    std::vector<Fill> fills;
    std::vector<Series> series;
    std::vector<Arrow> arrows;
    std::vector<Markers> markers;
    std::vector<Note> notes;
    bool legend = true;
    /// Where the legend goes; with legend_moves, another corner when fewer curve segments
    /// cross it there (and no note is under it), and outside the axes, below the x axis label
    /// (the plot rectangle gives it the room), when every corner would hide more than
    /// kLegendInsideShare of the panel's data or a note.
    Corner legend_corner = Corner::top_right;
    bool legend_moves = true;
    /// A colour bar right of the plot rectangle (which it narrows), for colour-mapped data.
    std::optional<ColorBar> color_bar;
    /// Whether a vector back end draws the fills and series as an embedded image (dense
    /// panels: see render/vector.h); the axes, text and legend stay vector.
    render::RegionRaster raster = render::RegionRaster::automatic;
    /// Drawn over the fills and curves (in the over pass: it changes every animation frame);
    /// with a colour bar, the bar shows its counts (1 to the most in a pixel). The density
    /// panels of a figure share one scale (the most in a pixel of any), so that they compare.
    std::optional<Density> density;
};

struct Figure {
    std::string title, subtitle;  ///< markup
    int rows = 0, columns = 0;    ///< 0 = chosen from the panel count
    bool share_x = false, share_y = false;
    std::vector<Panel> panels;
};

/// Where a panel ended up, for tests and overlays drawn afterwards.
struct PanelGeometry {
    glm::vec2 min, max;              ///< plot rectangle, logical px
    std::pair<double, double> x, y;  ///< data limits
    bool x_log = false, y_log = false;
    /// The colour bar's rectangle, logical px (min == max: none).
    glm::vec2 bar_min{0}, bar_max{0};
    /// The legend is outside the axes, below the x axis label.
    bool legend_outside = false;
    /// Pixel position of a data point.
    glm::vec2 to_pixel(glm::dvec2 p) const;
};

/// A text, legend or note box as draw_figure laid it out (logical px), for tests of placement.
struct LaidText {
    enum class Kind { title, subtitle, panel_title, axis_label, tick_label, note, legend };
    Kind kind = Kind::title;
    int panel = -1;  ///< the panel's index; -1: the figure's title and subtitle
    /// The texts of one legend (its box and entries) or one note (its box and text) share a
    /// group: they overlap on purpose. Every other text has a group of its own.
    int group = 0;
    text::TextBox box;
    std::string text;  ///< markup; "" for a legend's box
};

struct FigureLayout {
    std::vector<PanelGeometry> panels;
    /// The texts draw_figure drew, in drawing order (empty from layout_figure).
    std::vector<LaidText> texts;
};

/// The panels' data limits after auto-ranging, equal aspect and sharing, in a width x height
/// figure (logical px).
FigureLayout layout_figure(const Figure& figure, const Theme& theme, const text::Font& font,
                           int width, int height);

/// What draw_figure draws (see Series::chunk): all of it by default.
struct DrawParts {
    bool under = true;                         ///< the under pass
    int chunks_from = 0, chunks_to = 1 << 30;  ///< the pieces with chunk in [from, to)
    bool over = true;                          ///< the over pass
};

/// Clears the canvas to the theme's background and draws the figure (or the given parts of it);
/// returns its layout with the texts drawn. A note (Panel::notes, in panel fractions) too wide
/// for its panel is set smaller, one that would leave the plot is moved into it, and one that
/// would cover an earlier note is moved off it (place_note); a legend goes to the corner where
/// it hides the fewest curve segments and no note.
FigureLayout draw_figure(const Figure& figure, const Theme& theme, render::Canvas& canvas,
                         int width, int height, const DrawParts& parts = {});

/// The bins of `density` in the panel laid out as `g`, at `scale` output px per logical px: the
/// output pixels whose centres lie in the plot rectangle; a point falls in the pixel that
/// contains its position.
DensityGrid bin_density(const Density& density, const PanelGeometry& g, float scale);

/// The bins of a density in the panel laid out as `g` at `scale` (as bin_density's), without
/// counts: x0, y0, width and height.
DensityGrid density_shape(const PanelGeometry& g, float scale);

/// bin_density, or the density's own counts (Density::counts) placed in the panel; throws Error
/// when their shape (x0, y0, width, height) is not the panel's bins.
DensityGrid density_grid(const Density& density, const PanelGeometry& g, float scale);

/// The colour level (0 = empty, 1 ... 256) of a count: map_color(theme, (level - 1) / 255).
int density_level(std::uint32_t count, std::uint32_t max_count, bool log);

/// density_level of every count 0 ... max_count, or empty when max_count > 2^16 (the caller
/// then calls density_level per count): the colour map's table for one frame.
std::vector<std::uint16_t> density_levels(std::uint32_t max_count, bool log);

/// Density counts built from many threads' states at once: one histogram per worker (uint32
/// counts, allocated and touched once, reused frame after frame by clear()), summed in worker
/// order by grid(), so the grid has the same bytes whatever the number of workers. A state
/// goes to the bin bin_density puts it in (the same arithmetic, bit for bit).
class DensityBins {
  public:
    /// Bins for the panel laid out as `g` at `scale` output px per logical px (as
    /// bin_density), filled by `workers` >= 1 threads.
    DensityBins(const PanelGeometry& g, float scale, std::size_t workers = 1);

    /// Adds n states (q[i], v[i]) in data coordinates; non-finite states and those outside the
    /// plot rectangle are not counted. Calls with different workers may run at once.
    void add(std::size_t worker, const double* q, const double* v, std::size_t n);
    /// As add(), for points (q, v).
    void add_points(std::size_t worker, const glm::dvec2* points, std::size_t n);
    /// Empties every histogram (keeps the memory).
    void clear();
    /// The sum of the workers' histograms, its most in a pixel and its total. `out`'s counts
    /// are reused when their size fits.
    void grid_into(DensityGrid& out) const;
    DensityGrid grid() const;
    std::size_t workers() const { return counts_.size(); }
    /// The bins' x0, y0, width and height (density_shape), without counts.
    const DensityGrid& shape() const { return shape_; }

  private:
    template <class Get>
    void add_any(std::size_t worker, std::size_t n, Get get);
    template <bool XLog, bool YLog, class Get>
    void add_with(std::size_t worker, std::size_t n, Get get);

    DensityGrid shape_;  ///< x0, y0, width, height
    double s_ = 1, xa_ = 0, dx_ = 1, ya_ = 0, dy_ = 1, min_x_ = 0, w_ = 0, max_y_ = 0, h_ = 0;
    bool x_log_ = false, y_log_ = false;
    /// per worker: width * height bins and one last bin for the states not counted
    std::vector<std::vector<std::uint32_t>> counts_;
};

/// Grid shape for n panels when the figure does not say: up to 3 in a row, then near-square.
std::pair<int, int> grid_shape(int n, int rows, int columns);

}  // namespace phasespace::plot

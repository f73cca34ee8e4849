#include "plot/figure.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <tuple>

#include "core/error.h"
#include "plot/ticks.h"

namespace phasespace::plot {
namespace {

using glm::dvec2;
using glm::vec2;
using text::HAlign;
using text::TextStyle;
using text::VAlign;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Rect {
    vec2 min, max;
    float w() const { return max.x - min.x; }
    float h() const { return max.y - min.y; }
};

/// The cell of each panel and the room its decorations take.
struct Cell {
    Rect plot;
    vec2 title_anchor;
};

double axis_value(double v, bool log) { return log ? std::log10(v) : v; }

std::pair<double, double> data_range(const Panel& p, bool y) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    const bool log = y ? p.y.log : p.x.log;
    auto take = [&](dvec2 pt) {
        const double v = y ? pt.y : pt.x;
        if (!std::isfinite(v) || (log && v <= 0)) return;
        lo = std::min(lo, v), hi = std::max(hi, v);
    };
    for (const Series& s : p.series)
        for (dvec2 pt : s.points) take(pt);
    for (const Markers& m : p.markers)
        for (dvec2 pt : m.points) take(pt);
    for (const Fill& f : p.fills)
        for (dvec2 pt : f.polygon) take(pt);
    return {lo, hi};
}

std::pair<double, double> auto_limits(const Panel& p, bool y) {
    const Axis& axis = y ? p.y : p.x;
    if (axis.limits) return *axis.limits;
    auto [lo, hi] = data_range(p, y);
    if (axis.log) {
        if (!(lo > 0) || !std::isfinite(hi)) return {1e-3, 1};
        if (hi <= lo) hi = lo * 10;
        return {std::pow(10.0, std::floor(std::log10(lo) + 1e-9)),
                std::pow(10.0, std::ceil(std::log10(hi) - 1e-9))};
    }
    if (!std::isfinite(lo)) return {-1, 1};
    const double pad = (hi - lo) * 0.04;
    return nice_limits(lo - pad, hi + pad);
}

/// Stretches one axis so that the x:y pixel scale is `aspect` (px per x unit = aspect * px per
/// y unit), keeping the centre.
void apply_aspect(std::pair<double, double>& x, std::pair<double, double>& y, double aspect,
                  const Rect& r) {
    const double dx = x.second - x.first, dy = y.second - y.first;
    // px per x unit = r.w / dx, px per y unit = r.h / dy; want (r.w/dx) = aspect (r.h/dy)
    const double want_dx = r.w() * dy / (aspect * r.h());
    if (want_dx >= dx) {
        const double c = 0.5 * (x.first + x.second);
        x = {c - 0.5 * want_dx, c + 0.5 * want_dx};
    } else {
        const double want_dy = aspect * r.h() * dx / r.w();
        const double c = 0.5 * (y.first + y.second);
        y = {c - 0.5 * want_dy, c + 0.5 * want_dy};
    }
}

/// Equal aspect where axes may be exact (Axis::exact, the user's limits): widens an axis that is
/// not exact as apply_aspect would, and where that cannot give the aspect, narrows the plot
/// rectangle (keeping its centre) so that the exact limits are the ones shown.
void fit_aspect(PanelGeometry& g, const Panel& p, double aspect) {
    if (!p.x.exact && !p.y.exact) {
        apply_aspect(g.x, g.y, aspect, Rect{g.min, g.max});
        return;
    }
    const double w = g.max.x - g.min.x, h = g.max.y - g.min.y;
    double dx = g.x.second - g.x.first, dy = g.y.second - g.y.first;
    if (!(dx > 0) || !(dy > 0) || !(w > 0) || !(h > 0)) return;
    const double want_dx = w * dy / (aspect * h);
    if (want_dx >= dx && !p.x.exact) {
        const double c = 0.5 * (g.x.first + g.x.second);
        g.x = {c - 0.5 * want_dx, c + 0.5 * want_dx};
    } else if (want_dx < dx && !p.y.exact) {
        const double want_dy = aspect * h * dx / w;
        const double c = 0.5 * (g.y.first + g.y.second);
        g.y = {c - 0.5 * want_dy, c + 0.5 * want_dy};
    }
    dx = g.x.second - g.x.first, dy = g.y.second - g.y.first;
    const double px_x = w / dx, px_y = aspect * h / dy;  // px per x unit, as they must be equal
    if (px_x > px_y * (1 + 1e-9)) {
        const auto nw = static_cast<float>(px_y * dx), cx = 0.5f * (g.min.x + g.max.x);
        g.min.x = cx - 0.5f * nw, g.max.x = cx + 0.5f * nw;
    } else if (px_y > px_x * (1 + 1e-9)) {
        const auto nh = static_cast<float>(px_x * dy / aspect), cy = 0.5f * (g.min.y + g.max.y);
        g.min.y = cy - 0.5f * nh, g.max.y = cy + 0.5f * nh;
    }
}

/// Liang-Barsky: clips segment a-b to r; false when nothing is left.
bool clip_segment(vec2& a, vec2& b, const Rect& r) {
    float t0 = 0, t1 = 1;
    const vec2 d = b - a;
    const float p[4] = {-d.x, d.x, -d.y, d.y};
    const float q[4] = {a.x - r.min.x, r.max.x - a.x, a.y - r.min.y, r.max.y - a.y};
    for (int i = 0; i < 4; ++i) {
        if (p[i] == 0) {
            if (q[i] < 0) return false;
        } else {
            const float t = q[i] / p[i];
            if (p[i] < 0)
                t0 = std::max(t0, t);
            else
                t1 = std::min(t1, t);
        }
    }
    if (t0 > t1) return false;
    const vec2 a0 = a;
    a = a0 + t0 * d;
    b = a0 + t1 * d;
    return true;
}

bool finite(vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }

/// Scratch buffers reused across series, so drawing many does not allocate for each.
struct Scratch {
    std::vector<vec2> pts;
    std::vector<Color> cols;
};

/// Draws a series clipped to the plot rectangle (breaks become NaN points for the Canvas).
void draw_series(render::Canvas& canvas, const Series& s, const PanelGeometry& g,
                 Scratch& scratch) {
    const Rect r{g.min, g.max};
    std::vector<vec2>& pts = scratch.pts;
    std::vector<Color>& cols = scratch.cols;
    pts.clear();
    cols.clear();
    const bool ramp = !s.colors.empty();
    const vec2 nan(static_cast<float>(kNaN));
    auto push = [&](vec2 p, Color c) {
        pts.push_back(p);
        if (ramp) cols.push_back(c);
    };
    bool open = false;  // the last pushed point continues the line
    // Each point's pixel is computed once: `next` is point i + 1's, before clipping.
    vec2 next = s.points.empty() ? nan : g.to_pixel(s.points[0]);
    for (std::size_t i = 0; i + 1 < s.points.size(); ++i) {
        vec2 a = next;
        next = g.to_pixel(s.points[i + 1]);
        vec2 b = next;
        const Color ca = ramp ? s.colors[i] : s.color, cb = ramp ? s.colors[i + 1] : s.color;
        if (!finite(a) || !finite(b) || !clip_segment(a, b, r)) {
            if (open) push(nan, ca);
            open = false;
            continue;
        }
        if (!open) push(a, ca);
        push(b, cb);
        const bool clipped_end = b != next;
        open = !clipped_end;
        if (clipped_end) push(nan, cb);
    }
    if (pts.size() < 2) return;
    render::LineStyle style{.width = s.width, .color = s.color, .dash = s.dash, .gap = s.gap};
    if (ramp) {
        canvas.polyline(pts, cols, style);
    } else {
        canvas.polyline(pts, style);
    }
}

/// Sutherland-Hodgman against the plot rectangle.
std::vector<vec2> clip_polygon(std::vector<vec2> poly, const Rect& r) {
    auto clip = [](const std::vector<vec2>& in, auto inside, auto cross) {
        std::vector<vec2> out;
        for (std::size_t i = 0; i < in.size(); ++i) {
            const vec2 a = in[i], b = in[(i + 1) % in.size()];
            const bool ia = inside(a), ib = inside(b);
            if (ia) out.push_back(a);
            if (ia != ib) out.push_back(cross(a, b));
        }
        return out;
    };
    auto edge = [&](int axis, float v, bool keep_greater) {
        poly = clip(
            poly, [&](vec2 p) { return keep_greater ? p[axis] >= v : p[axis] <= v; },
            [&](vec2 a, vec2 b) {
                const float t = (v - a[axis]) / (b[axis] - a[axis]);
                return a + t * (b - a);
            });
    };
    edge(0, r.min.x, true);
    edge(0, r.max.x, false);
    edge(1, r.min.y, true);
    edge(1, r.max.y, false);
    return poly;
}

bool inside(vec2 p, const Rect& r) {
    return p.x >= r.min.x && p.x <= r.max.x && p.y >= r.min.y && p.y <= r.max.y;
}

/// The width a panel's colour bar takes right of its plot rectangle (0: none): gap, bar, tick
/// labels and the vertical label.
float color_bar_room(const Panel& p, const Theme& t) {
    return p.color_bar ? t.tick_size * 5.2f + t.label_size * 1.8f + 30.0f : 0.0f;
}

/// The colour bar's rectangle right of plot rectangle `r`.
Rect color_bar_rect(const Rect& r, const Theme& t) {
    const float x0 = r.max.x + 0.6f * t.tick_size + 8.0f;
    return {{x0, r.min.y}, {x0 + 20.0f, r.max.y}};
}

struct Metrics {
    float margin, header, title_h, left, bottom, right, top;
};

Metrics metrics(const Figure& f, const Theme& t, float width) {
    Metrics m{};
    m.margin = std::max(12.0f, 0.012f * width);
    m.header = 0;
    if (!f.title.empty()) m.header += t.title_size * 1.35f;
    if (!f.subtitle.empty()) m.header += t.subtitle_size * 1.35f;
    if (m.header > 0) m.header += t.subtitle_size * 0.4f;
    m.title_h = t.panel_title_size * 1.45f;
    m.left = t.tick_size * 3.6f + t.label_size * 1.7f;
    m.bottom = t.tick_size * 1.7f + t.label_size * 1.9f;
    m.right = t.tick_size * 1.2f;
    m.top = t.tick_size * 0.6f;
    return m;
}

/// The panels' cells; `legend_room[i]` (when given) is the height panel i's legend takes below
/// its plot rectangle (0: the legend is inside): every plot rectangle of its row gives up the
/// most any of the row takes, so that the row's axes stay aligned.
std::vector<Cell> cells(const Figure& f, const Theme& t, int width, int height,
                        const std::vector<float>& legend_room = {}) {
    const Metrics m = metrics(f, t, static_cast<float>(width));
    const auto [rows, cols] = grid_shape(static_cast<int>(f.panels.size()), f.rows, f.columns);
    const float x0 = m.margin, y0 = m.margin + m.header;
    const float cw = (static_cast<float>(width) - 2 * m.margin) / static_cast<float>(cols);
    const float ch = (static_cast<float>(height) - y0 - m.margin) / static_cast<float>(rows);
    std::vector<Cell> out;
    for (std::size_t i = 0; i < f.panels.size(); ++i) {
        const int r = static_cast<int>(i) / cols, c = static_cast<int>(i) % cols;
        const vec2 cmin(x0 + cw * static_cast<float>(c), y0 + ch * static_cast<float>(r));
        const float title = f.panels[i].title.empty() ? 0 : m.title_h;
        Cell cell;
        cell.plot = {cmin + vec2(m.left, m.top + title), cmin + vec2(cw - m.right, ch - m.bottom)};
        cell.plot.max.x -= color_bar_room(f.panels[i], t);
        float room = 0;
        for (std::size_t j = static_cast<std::size_t>(r * cols);
             j < std::min(legend_room.size(), static_cast<std::size_t>((r + 1) * cols)); ++j)
            room = std::max(room, legend_room[j]);
        cell.plot.max.y -= room;
        cell.title_anchor =
            vec2(0.5f * (cell.plot.min.x + cell.plot.max.x), cmin.y + t.panel_title_size * 1.05f);
        out.push_back(cell);
    }
    return out;
}

/// What the drawing of one figure shares.
struct Painter {
    render::Canvas& canvas;
    const Theme& t;
    const text::Font& font;
    std::vector<LaidText>* laid = nullptr;  ///< the texts drawn, for FigureLayout::texts
    mutable int panel = -1;                 ///< the panel being drawn
    mutable int group = 0;                  ///< the group of the next text (see LaidText)

    /// A text of its own group, recorded in `laid`.
    void text(LaidText::Kind kind, const std::string& str, vec2 at, float size, HAlign h, VAlign v,
              Color c, bool vertical = false) const {
        ++group;
        text_in_group(kind, str, at, size, h, v, c, vertical);
    }
    /// A text of the current group (a legend entry, a note on its box).
    void text_in_group(LaidText::Kind kind, const std::string& str, vec2 at, float size, HAlign h,
                       VAlign v, Color c, bool vertical = false) const {
        if (str.empty()) return;
        const TextStyle style{.size_px = size, .halign = h, .valign = v, .vertical = vertical};
        canvas.text(str, at, style, c);
        record(kind, font.measure(str, at, style), str);
    }
    /// A box (a legend's, a note's) of the current group.
    void record(LaidText::Kind kind, const text::TextBox& box, const std::string& str) const {
        if (laid) laid->push_back({kind, panel, group, box, str});
    }
};

/// The index of a panel's first piece (series of an animation chunk): the series before it are
/// drawn in the under pass, the ones after it in the over pass.
std::size_t first_piece(const Panel& p) {
    std::size_t k = 0;
    while (k < p.series.size() && p.series[k].chunk < 0) ++k;
    return k;
}

/// Arrows from `from` to `to`, each a line and a head; those not inside the plot are left out.
void draw_arrows(const Painter& d, const Panel& p, const PanelGeometry& g, const Rect& r) {
    for (const Arrow& a : p.arrows) {
        const vec2 b = g.to_pixel(a.to), f0 = g.to_pixel(a.from);
        if (!finite(b) || !finite(f0) || !inside(b, r) || !inside(f0, r)) continue;
        const vec2 dir = b - f0;
        const float len = std::sqrt(dir.x * dir.x + dir.y * dir.y);
        if (len < 1e-3f) continue;
        const vec2 u = dir / len, nrm(-u.y, u.x);
        const float head = a.head;
        const vec2 base = b - u * head;
        if (len > head) {
            d.canvas.line(f0, base + u * (0.3f * head),
                          render::LineStyle{.width = a.width, .color = a.color});
        }
        const vec2 tri[3] = {b, base + nrm * (0.45f * head), base - nrm * (0.45f * head)};
        d.canvas.polygon(tri, a.color);
    }
}

void draw_markers(const Painter& d, const Panel& p, const PanelGeometry& g, const Rect& r) {
    for (const Markers& mk : p.markers) {
        std::vector<vec2> pts;
        for (dvec2 q : mk.points) {
            const vec2 pp = g.to_pixel(q);
            if (finite(pp) && inside(pp, r)) pts.push_back(pp);
        }
        d.canvas.markers(pts, mk.style);
    }
}

/// The panel's title and axis labels.
void draw_labels(const Painter& d, const Panel& p, const Rect& r, const Cell& cell,
                 const Metrics& m) {
    const Theme& t = d.t;
    d.text(LaidText::Kind::panel_title, p.title, cell.title_anchor, t.panel_title_size,
           HAlign::center, VAlign::baseline, t.text);
    d.text(LaidText::Kind::axis_label, p.x.label,
           {0.5f * (r.min.x + r.max.x), r.max.y + m.bottom - t.label_size * 0.35f}, t.label_size,
           HAlign::center, VAlign::bottom, t.text);
    d.text(LaidText::Kind::axis_label, p.y.label,
           {r.min.x - m.left + t.label_size * 0.2f, 0.5f * (r.min.y + r.max.y)}, t.label_size,
           HAlign::center, VAlign::top, t.text, true);
}

/// The box of a note at `at` in `size`: its ink box padded by a quarter of the size.
text::TextBox padded_note_box(const text::Font& font, const Note& note, vec2 at, float size) {
    text::TextBox box = font.measure(
        note.text, at, TextStyle{.size_px = size, .halign = note.halign, .valign = note.valign});
    const float pad = 0.25f * size;
    box.min -= pad;
    box.max += pad;
    return box;
}

bool overlaps(const text::TextBox& a, const text::TextBox& b) {
    return a.min.x < b.max.x && b.min.x < a.max.x && a.min.y < b.max.y && b.min.y < a.max.y;
}

/// Where a note in panel fractions goes: set smaller (down to 60 %) when wider than the plot,
/// moved into the plot when it would leave it, and moved off the notes placed before it (down
/// from the top half, up from the bottom half) while it stays in the plot. Sets `at`, `size`
/// and the padded `box`.
void place_note(const text::Font& font, const Note& note, const Rect& r,
                const std::vector<text::TextBox>& placed, vec2& at, float& size,
                text::TextBox& box) {
    const float room = r.w() - 8;
    box = padded_note_box(font, note, at, size);
    if (box.width() > room && box.width() > 0) {
        size = std::max(size * 0.6f, size * room / box.width() * 0.98f);
        box = padded_note_box(font, note, at, size);
    }
    // into the plot (4 px from its frame)
    vec2 shift(0);
    if (box.max.x > r.max.x - 4) shift.x = r.max.x - 4 - box.max.x;
    if (box.min.x + shift.x < r.min.x + 4) shift.x = r.min.x + 4 - box.min.x;
    if (box.max.y > r.max.y - 4) shift.y = r.max.y - 4 - box.max.y;
    if (box.min.y + shift.y < r.min.y + 4) shift.y = r.min.y + 4 - box.min.y;
    // off the notes before it
    const bool down = at.y + shift.y < 0.5f * (r.min.y + r.max.y);
    for (int tries = 0; tries < 16; ++tries) {
        const text::TextBox moved{box.min + shift, box.max + shift};
        const text::TextBox* hit = nullptr;
        for (const text::TextBox& b : placed)
            if (overlaps(moved, b)) hit = &b;
        if (!hit) break;
        const float dy = down ? hit->max.y + 2 - moved.min.y : hit->min.y - 2 - moved.max.y;
        if (moved.min.y + dy < r.min.y || moved.max.y + dy > r.max.y) break;  // no room
        shift.y += dy;
    }
    at += shift;
    box.min += shift;
    box.max += shift;
}

/// A note where place_note put it.
struct PlacedNote {
    const Note* note;
    vec2 at;
    float size;
    text::TextBox box;  ///< padded
};

/// Where the panel's notes go (place_note), in order; notes without text or position are
/// left out.
std::vector<PlacedNote> place_notes(const text::Font& font, const Theme& t, const Panel& p,
                                    const PanelGeometry& g) {
    const Rect r{g.min, g.max};
    std::vector<PlacedNote> out;
    std::vector<text::TextBox> boxes;
    for (const Note& note : p.notes) {
        vec2 at = note.in_data ? g.to_pixel(note.at)
                               : vec2(r.min.x + static_cast<float>(note.at.x) * r.w(),
                                      r.min.y + static_cast<float>(note.at.y) * r.h());
        if (!finite(at) || note.text.empty()) continue;
        float size = note.size > 0 ? note.size : t.annotation_size;
        text::TextBox box;
        if (note.in_data) {
            box = padded_note_box(font, note, at, size);
        } else {
            place_note(font, note, r, boxes, at, size, box);
        }
        boxes.push_back(box);
        out.push_back({&note, at, size, box});
    }
    return out;
}

std::vector<text::TextBox> boxes_of(const std::vector<PlacedNote>& notes) {
    std::vector<text::TextBox> out;
    for (const PlacedNote& n : notes) out.push_back(n.box);
    return out;
}

/// Notes, each on a box so that curves under it do not hide it (the legend's fill; on a
/// transparent background the slide's colour); the boxes.
std::vector<text::TextBox> draw_notes(const Painter& d, const Panel& p, const PanelGeometry& g) {
    const Theme& t = d.t;
    const std::vector<PlacedNote> placed = place_notes(d.font, t, p, g);
    for (const PlacedNote& n : placed) {
        ++d.group;
        d.record(LaidText::Kind::note, n.box, "");
        // On a transparent background the box is the colour of the slide the theme is made
        // for, opaque: unseen there where the note lies on nothing, and the ground its colours
        // are checked on (theme_test) where it lies on data.
        d.canvas.rect(n.box.min, n.box.max, t.background.a >= 1.0f ? t.legend_fill : t.slide);
        d.text_in_group(LaidText::Kind::note, n.note->text, n.at, n.size, n.note->halign,
                        n.note->valign, n.note->color.value_or(t.text));
    }
    return boxes_of(placed);
}

struct LegendEntry {
    std::string label;
    Color color;
    float dash, gap;
    bool marker;
    render::MarkerStyle ms;
};

std::vector<LegendEntry> legend_entries(const Panel& p) {
    std::vector<LegendEntry> entries;
    for (const Series& ser : p.series)
        if (!ser.label.empty())
            entries.push_back({ser.label, ser.color, ser.dash, ser.gap, false, {}});
    for (const Markers& mk : p.markers)
        if (!mk.label.empty()) entries.push_back({mk.label, mk.style.fill, 0, 0, true, mk.style});
    return entries;
}

/// The top-left of a w x h legend box in corner `c` of the plot.
vec2 legend_origin(Corner c, const Rect& r, vec2 size) {
    const bool right = c == Corner::top_right || c == Corner::bottom_right;
    const bool top = c == Corner::top_right || c == Corner::top_left;
    return vec2(right ? r.max.x - 10 - size.x : r.min.x + 10,
                top ? r.min.y + 10 : r.max.y - 10 - size.y);
}

/// How much a legend box at `lo` hides: the length of curve inside it (in 2 px samples) and
/// the markers under it (counted up to `limit`), a note under it as a million.
std::size_t legend_hides(const Panel& p, const PanelGeometry& g, vec2 lo, vec2 size,
                         const std::vector<text::TextBox>& notes, std::size_t limit) {
    const vec2 hi = lo + size;
    std::size_t n = 0;
    for (const text::TextBox& b : notes) {
        if (b.min.x < hi.x && b.max.x > lo.x && b.min.y < hi.y && b.max.y > lo.y) n += 1000000;
    }
    const Rect box{lo, hi};
    for (const Series& ser : p.series) {  // segments through the box
        if (ser.guide) continue;
        vec2 a = ser.points.empty() ? vec2(0) : g.to_pixel(ser.points[0]);
        for (std::size_t k = 1; k < ser.points.size() && n < limit; ++k) {
            const vec2 b = g.to_pixel(ser.points[k]);
            vec2 ca = a, cb = b;
            if (std::max(a.x, b.x) >= lo.x && std::min(a.x, b.x) <= hi.x &&
                std::max(a.y, b.y) >= lo.y && std::min(a.y, b.y) <= hi.y && finite(a) &&
                finite(b) && clip_segment(ca, cb, box)) {
                // by length (a sample every 2 px), so that one long segment counts as much
                // as the many short ones of a curve drawn through the same place
                n += std::max<std::size_t>(
                    1, static_cast<std::size_t>(std::hypot(cb.x - ca.x, cb.y - ca.y) / 2));
            }
            a = b;
        }
    }
    for (const Markers& m : p.markers) {  // marker centres in the box
        for (std::size_t k = 0; k < m.points.size() && n < limit; ++k) {
            const vec2 c = g.to_pixel(m.points[k]);
            if (finite(c) && c.x >= lo.x && c.x <= hi.x && c.y >= lo.y && c.y <= hi.y) ++n;
        }
    }
    return n;
}

/// The panel's legend corner, unless fewer curve segments cross another one (and no note).
Corner legend_corner(const Panel& p, const PanelGeometry& g, const Rect& r, vec2 size,
                     const std::vector<text::TextBox>& notes) {
    Corner corner = p.legend_corner;
    std::size_t least =
        p.legend_moves ? legend_hides(p, g, legend_origin(corner, r, size), size, notes, SIZE_MAX)
                       : 0;
    for (const Corner c :
         {Corner::top_right, Corner::top_left, Corner::bottom_right, Corner::bottom_left}) {
        if (least == 0) break;
        if (c == p.legend_corner) continue;
        const std::size_t n = legend_hides(p, g, legend_origin(c, r, size), size, notes, least);
        if (n < least) least = n, corner = c;
    }
    return corner;
}

/// The most of a plot rectangle's height a legend below it may take.
constexpr float kLegendMostBelow = 0.35f;

/// A legend's shape: its entries in `columns` columns of `column_w` px, filled row by row.
struct LegendShape {
    int columns = 1;
    float column_w = 0;
    vec2 size{0};  ///< the box; 0 x 0: no entries
};

/// The shape of the legend box of `entries` in as many columns as fit `max_width` px (at
/// least one; max_width <= 0: one column).
LegendShape legend_shape(const text::Font& font, const Theme& t,
                         const std::vector<LegendEntry>& entries, float max_width = 0) {
    LegendShape shape;
    if (entries.empty()) return shape;
    const float row = t.legend_size * 1.45f, sample = t.legend_size * 2.0f;
    float text_w = 0;
    for (const LegendEntry& e : entries) {
        const text::TextBox b = font.measure(e.label, {0, 0}, TextStyle{.size_px = t.legend_size});
        text_w = std::max(text_w, b.width());
    }
    const float pad = t.legend_size * 0.5f;
    shape.column_w = pad * 2 + sample + text_w;
    const int n = static_cast<int>(entries.size());
    if (max_width > 0)
        shape.columns = std::clamp(static_cast<int>((max_width - pad) / shape.column_w), 1, n);
    const int rows = (n + shape.columns - 1) / shape.columns;
    shape.size = vec2(pad + shape.column_w * static_cast<float>(shape.columns),
                      pad * 2 + row * static_cast<float>(rows) - t.legend_size * 0.45f);
    return shape;
}

/// The gap between the axis label under a plot rectangle and a legend below it.
float below_legend_gap(const Theme& t) { return 0.2f * t.label_size; }

/// The share of the data in the plot rectangle of the panel laid out as `g` that a moving
/// legend of `size` hides in its best corner (curve length and markers, see legend_hides); 1
/// when it would cover a note; 0 without data or legend.
double legend_hidden_share(const text::Font& font, const Theme& t, const Panel& p,
                           const PanelGeometry& g, vec2 size) {
    if (!p.legend || !p.legend_moves || size.x <= 0) return 0;
    const Rect r{g.min, g.max};
    const std::vector<text::TextBox> notes = boxes_of(place_notes(font, t, p, g));
    const std::size_t all = legend_hides(p, g, r.min, r.max - r.min, {}, SIZE_MAX);
    const Corner c = legend_corner(p, g, r, size, notes);
    const std::size_t hidden = legend_hides(p, g, legend_origin(c, r, size), size, notes, SIZE_MAX);
    if (hidden >= 1000000) return 1;  // a note under it
    return all > 0 ? static_cast<double>(hidden) / static_cast<double>(all) : 0.0;
}

/// The legend, in a corner inside the panel, or outside it: below the x axis label, centred
/// under the plot rectangle, in as many columns as fit its width.
void draw_legend(const Painter& d, const Panel& p, const PanelGeometry& g, const Rect& r,
                 const Cell& cell, const Metrics& m, const std::vector<text::TextBox>& notes) {
    const Theme& t = d.t;
    const std::vector<LegendEntry> entries = legend_entries(p);
    if (entries.empty()) return;
    const float row = t.legend_size * 1.45f, sample = t.legend_size * 2.0f;
    const float pad = t.legend_size * 0.5f;
    // columns as many as fit the cell's plot width (equal aspect may narrow the plot itself)
    const LegendShape shape =
        legend_shape(d.font, t, entries, g.legend_outside ? cell.plot.w() : 0);
    const vec2 size = shape.size;
    const vec2 bmin =
        g.legend_outside
            ? vec2(0.5f * (r.min.x + r.max.x - size.x), r.max.y + m.bottom + below_legend_gap(t))
            : legend_origin(legend_corner(p, g, r, size, notes), r, size);
    d.canvas.rect(bmin, bmin + size, t.legend_fill, with_alpha(t.frame, 0.35f), 1.0f);
    ++d.group;
    d.record(LaidText::Kind::legend, text::TextBox{bmin, bmin + size}, "");
    for (std::size_t k = 0; k < entries.size(); ++k) {
        const LegendEntry& e = entries[k];
        const int col = static_cast<int>(k) % shape.columns;
        const int line = static_cast<int>(k) / shape.columns;
        const float x0 = bmin.x + pad + shape.column_w * static_cast<float>(col);
        const float cy =
            bmin.y + pad + row * (static_cast<float>(line) + 0.5f) - t.legend_size * 0.2f;
        if (e.marker) {
            d.canvas.marker({x0 + sample * 0.5f, cy}, e.ms);
        } else {
            d.canvas.line(
                {x0, cy}, {x0 + sample, cy},
                render::LineStyle{
                    .width = t.line_width, .color = e.color, .dash = e.dash, .gap = e.gap});
        }
        d.text_in_group(LaidText::Kind::legend, e.label, {x0 + pad + sample, cy}, t.legend_size,
                        HAlign::left, VAlign::middle, t.text);
    }
}

/// A colour bar in `bar`: the map in thin bands from min (bottom) to max (top), framed, with
/// ticks and labels right of it and the bar's label beyond them.
void draw_color_bar(const Painter& d, const ColorBar& cb, const Rect& bar) {
    const Theme& t = d.t;
    const int bands = std::max(2, static_cast<int>(bar.h() / 2));
    for (int i = 0; i < bands; ++i) {
        const float y1 = bar.max.y - bar.h() * static_cast<float>(i) / static_cast<float>(bands);
        const float y0 =
            bar.max.y - bar.h() * static_cast<float>(i + 1) / static_cast<float>(bands);
        const double u = (i + 0.5) / bands;
        d.canvas.rect({bar.min.x, y0}, {bar.max.x, y1}, map_color(t, u));
    }
    d.canvas.rect(bar.min, bar.max, {0, 0, 0, 0}, t.frame, t.frame_width);
    if (!(cb.max > cb.min) || (cb.log && !(cb.min > 0))) return;
    const Ticks ticks =
        cb.log ? log_ticks(cb.min, cb.max)
               : nice_ticks(cb.min, cb.max, std::max(3, static_cast<int>(bar.h() / 110)));
    const double lo = axis_value(cb.min, cb.log), hi = axis_value(cb.max, cb.log);
    const render::LineStyle tick{.width = t.frame_width, .color = t.frame};
    for (double v : ticks.values) {
        const double u = (axis_value(v, cb.log) - lo) / (hi - lo);
        if (!(u >= -1e-9 && u <= 1 + 1e-9)) continue;
        const float y = bar.max.y - static_cast<float>(u) * bar.h();
        d.canvas.line({bar.max.x, y}, {bar.max.x + 6, y}, tick);
        d.text(LaidText::Kind::tick_label, cb.log ? log_tick_label(v) : tick_label(v, ticks.step),
               {bar.max.x + 9, y}, t.tick_size, HAlign::left, VAlign::middle, t.muted);
    }
    d.text(LaidText::Kind::axis_label, cb.label,
           {bar.max.x + t.tick_size * 4.2f + 9, 0.5f * (bar.min.y + bar.max.y)}, t.label_size,
           HAlign::center, VAlign::top, t.text, true);
}

/// The density's bins as pixel-exact rectangles: each row's runs of one colour level.
void draw_density(render::Canvas& canvas, const DensityGrid& grid, bool log, const Theme& theme) {
    if (grid.width <= 0 || grid.height <= 0) return;
    const float s = canvas.scale();
    const std::vector<std::uint16_t> table = density_levels(grid.max_count, log);
    // the map's colour of each level, once per draw, as the image's bytes (level 0: transparent)
    std::array<io::Rgba8, 257> colors{};
    for (int level = 1; level <= 256; ++level)
        colors[level] = render::to_rgba8(map_color(theme, (level - 1) / 255.0));
    // one pixel of the image per bin: the bins are the output pixels under the panel
    io::Image& image =
        canvas.image({static_cast<float>(grid.x0) / s, static_cast<float>(grid.y0) / s},
                     {static_cast<float>(grid.x0 + grid.width) / s,
                      static_cast<float>(grid.y0 + grid.height) / s},
                     grid.width, grid.height);
    std::uint8_t* out = image.bytes().data();
    const std::uint32_t* c = grid.counts.data();
    const std::size_t n = grid.counts.size();
    for (std::size_t i = 0; i < n; ++i, out += 4) {
        const int level =
            table.empty() ? density_level(c[i], grid.max_count, log) : int{table[c[i]]};
        const io::Rgba8 rgba = colors[static_cast<std::size_t>(level)];
        out[0] = rgba.r, out[1] = rgba.g, out[2] = rgba.b, out[3] = rgba.a;
    }
}

/// A panel's background, grid, ticks, fills and the series before its first piece (all of them
/// when the figure has no pieces).
void draw_panel_under(const Painter& d, const Panel& p, const PanelGeometry& g, bool chunked,
                      Scratch& scratch) {
    const Theme& t = d.t;
    render::Canvas& canvas = d.canvas;
    const Rect r{g.min, g.max};
    if (t.panel.a > 0) canvas.rect(r.min, r.max, t.panel);
    // grid and ticks
    const Ticks xt =
        p.x.log ? log_ticks(g.x.first, g.x.second)
                : nice_ticks(g.x.first, g.x.second, std::max(3, static_cast<int>(r.w() / 160)));
    const Ticks yt =
        p.y.log ? log_ticks(g.y.first, g.y.second)
                : nice_ticks(g.y.first, g.y.second, std::max(3, static_cast<int>(r.h() / 110)));
    const render::LineStyle grid{.width = 1.0f, .color = t.grid};
    const render::LineStyle tick{.width = t.frame_width, .color = t.frame};
    for (double v : xt.values) {
        const float x = g.to_pixel({v, g.y.first}).x;
        if (x < r.min.x - 0.5f || x > r.max.x + 0.5f) continue;
        canvas.line({x, r.min.y}, {x, r.max.y}, grid);
        canvas.line({x, r.max.y}, {x, r.max.y + 6}, tick);
        d.text(LaidText::Kind::tick_label, p.x.log ? log_tick_label(v) : tick_label(v, xt.step),
               {x, r.max.y + 8 + t.tick_size * 0.2f}, t.tick_size, HAlign::center, VAlign::top,
               t.muted);
    }
    for (double v : yt.values) {
        const float yy = g.to_pixel({g.x.first, v}).y;
        if (yy < r.min.y - 0.5f || yy > r.max.y + 0.5f) continue;
        canvas.line({r.min.x, yy}, {r.max.x, yy}, grid);
        canvas.line({r.min.x - 6, yy}, {r.min.x, yy}, tick);
        d.text(LaidText::Kind::tick_label, p.y.log ? log_tick_label(v) : tick_label(v, yt.step),
               {r.min.x - 10, yy}, t.tick_size, HAlign::right, VAlign::middle, t.muted);
    }
    // content, clipped to the plot rectangle
    canvas.begin_region(r.min, r.max, p.raster);
    for (const Fill& fill : p.fills) {
        std::vector<vec2> poly;
        for (dvec2 q : fill.polygon) poly.push_back(g.to_pixel(q));
        poly = clip_polygon(std::move(poly), r);
        if (poly.size() >= 3) canvas.polygon(poly, fill.fill, fill.outline);
    }
    const std::size_t pieces = first_piece(p);
    for (std::size_t k = 0; k < pieces; ++k) draw_series(canvas, p.series[k], g, scratch);
    if (!chunked) {
        for (std::size_t k = pieces; k < p.series.size(); ++k)
            draw_series(canvas, p.series[k], g, scratch);
    }
    canvas.end_region();
}

/// What is drawn over a panel's series: the series after its pieces that are not pieces,
/// arrows, markers, the frame, labels, notes and the legend.
void draw_panel_over(const Painter& d, const Panel& p, const PanelGeometry& g, const Cell& cell,
                     const Metrics& m, bool chunked, Scratch& scratch, DensityGrid* density,
                     std::uint32_t density_max) {
    const Rect r{g.min, g.max};
    if (chunked) {
        for (std::size_t k = first_piece(p); k < p.series.size(); ++k)
            if (p.series[k].chunk < 0) draw_series(d.canvas, p.series[k], g, scratch);
    }
    DensityGrid none;
    DensityGrid& grid = density ? *density : none;
    if (p.density) {
        grid.max_count = std::max(grid.max_count, density_max);
        draw_density(d.canvas, grid, p.density->log, d.t);
    }
    draw_arrows(d, p, g, r);
    draw_markers(d, p, g, r);
    d.canvas.rect(r.min, r.max, {0, 0, 0, 0}, d.t.frame, d.t.frame_width);
    draw_labels(d, p, r, cell, m);
    if (p.color_bar) {
        ColorBar cb = *p.color_bar;
        if (p.density) {  // the counts: 1 (log) or 0 (linear) to the most in a pixel
            cb.log = p.density->log;
            cb.min = cb.log ? 1 : 0;
            cb.max = std::max<double>(grid.max_count, 1);
        }
        draw_color_bar(d, cb, color_bar_rect(r, d.t));
    }
    const std::vector<text::TextBox> notes = draw_notes(d, p, g);
    if (p.legend) draw_legend(d, p, g, r, cell, m, notes);
}

}  // namespace

glm::vec2 PanelGeometry::to_pixel(glm::dvec2 p) const {
    const double xa = axis_value(x.first, x_log), xb = axis_value(x.second, x_log);
    const double ya = axis_value(y.first, y_log), yb = axis_value(y.second, y_log);
    const double u = (axis_value(p.x, x_log) - xa) / (xb - xa);
    const double w = (axis_value(p.y, y_log) - ya) / (yb - ya);
    return {static_cast<float>(min.x + u * (max.x - min.x)),
            static_cast<float>(max.y - w * (max.y - min.y))};
}

void DensityBins::clear() {
    for (auto& c : counts_) std::fill(c.begin(), c.end(), 0u);
}

void DensityBins::grid_into(DensityGrid& out) const {
    const std::size_t bins = counts_[0].size() - 1;
    out.x0 = shape_.x0, out.y0 = shape_.y0, out.width = shape_.width, out.height = shape_.height;
    out.counts.resize(bins);
    std::copy_n(counts_[0].begin(), bins, out.counts.begin());
    for (std::size_t w = 1; w < counts_.size(); ++w)
        for (std::size_t i = 0; i < bins; ++i) out.counts[i] += counts_[w][i];
    std::uint32_t most = 0;
    std::uint64_t total = 0;
    for (std::size_t i = 0; i < bins; ++i) {
        most = std::max(most, out.counts[i]);
        total += out.counts[i];
    }
    out.max_count = most, out.total = total;
}

DensityGrid DensityBins::grid() const {
    DensityGrid out;
    grid_into(out);
    return out;
}

DensityGrid bin_density(const Density& density, const PanelGeometry& g, float scale) {
    DensityBins bins(g, scale, 1);
    bins.add_points(0, density.points.data(), density.points.size());
    return bins.grid();
}

DensityGrid density_grid(const Density& density, const PanelGeometry& g, float scale) {
    if (!density.counts) return bin_density(density, g, scale);
    DensityGrid shape = density_shape(g, scale);
    const DensityGrid& c = *density.counts;
    if (c.width != shape.width || c.height != shape.height ||
        c.counts.size() != static_cast<std::size_t>(shape.width) * shape.height ||
        c.x0 != shape.x0 || c.y0 != shape.y0) {
        throw Error("density counts of " + std::to_string(c.width) + " x " +
                    std::to_string(c.height) + " bins at (" + std::to_string(c.x0) + ", " +
                    std::to_string(c.y0) + ") do not fit the panel's " +
                    std::to_string(shape.width) + " x " + std::to_string(shape.height) + " at (" +
                    std::to_string(shape.x0) + ", " + std::to_string(shape.y0) + ")");
    }
    shape.counts = c.counts;
    shape.max_count = 0, shape.total = 0;
    for (const std::uint32_t n : shape.counts) {
        shape.max_count = std::max(shape.max_count, n);
        shape.total += n;
    }
    return shape;
}

int density_level(std::uint32_t count, std::uint32_t max_count, bool log) {
    if (count == 0) return 0;
    double t = 1;
    if (log) {
        if (max_count > 1) t = std::log(static_cast<double>(count)) / std::log(max_count);
    } else {
        t = static_cast<double>(count) / max_count;
    }
    return 1 + static_cast<int>(std::lround(std::clamp(t, 0.0, 1.0) * 255));
}

std::vector<std::uint16_t> density_levels(std::uint32_t max_count, bool log) {
    std::vector<std::uint16_t> out;
    if (max_count > (1u << 16)) return out;
    out.resize(std::size_t{max_count} + 1);
    for (std::uint32_t c = 0; c <= max_count; ++c)
        out[c] = static_cast<std::uint16_t>(density_level(c, max_count, log));
    return out;
}

std::pair<int, int> grid_shape(int n, int rows, int columns) {
    n = std::max(n, 1);
    if (rows > 0 && columns > 0) return {rows, columns};
    if (columns > 0) return {(n + columns - 1) / columns, columns};
    if (rows > 0) return {rows, (n + rows - 1) / rows};
    if (n <= 3) return {1, n};
    const int c = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n) * 16.0 / 9.0)));
    return {(n + c - 1) / c, c};
}

namespace {

/// The layout of the panels in cells `cs` (limits, sharing, aspect).
FigureLayout layout_in_cells(const Figure& f, const Theme& t, const std::vector<Cell>& cs) {
    FigureLayout out;
    for (std::size_t i = 0; i < f.panels.size(); ++i) {
        const Panel& p = f.panels[i];
        PanelGeometry g;
        g.min = cs[i].plot.min;
        g.max = cs[i].plot.max;
        g.x_log = p.x.log;
        g.y_log = p.y.log;
        if (p.color_bar) {
            const Rect bar = color_bar_rect(cs[i].plot, t);
            g.bar_min = bar.min, g.bar_max = bar.max;
        }
        g.x = auto_limits(p, false);
        g.y = auto_limits(p, true);
        out.panels.push_back(g);
    }
    auto share = [&](bool y) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (const PanelGeometry& g : out.panels) {
            const auto& r = y ? g.y : g.x;
            lo = std::min(lo, r.first), hi = std::max(hi, r.second);
        }
        for (PanelGeometry& g : out.panels) (y ? g.y : g.x) = {lo, hi};
    };
    if (f.share_x) share(false);
    if (f.share_y) share(true);
    for (std::size_t i = 0; i < f.panels.size(); ++i) {
        const Panel& p = f.panels[i];
        PanelGeometry& g = out.panels[i];
        if (p.aspect && !p.x.log && !p.y.log) fit_aspect(g, p, *p.aspect);
    }
    return out;
}

/// What a panel's legend takes below its plot rectangle: the height, and the share of data it
/// would hide in its best corner inside (legend_hidden_share).
struct LegendRoom {
    std::vector<float> below;   ///< the height a legend below takes (0: no legend that moves)
    std::vector<double> share;  ///< in the layout it was measured on
};

LegendRoom legend_room(const Figure& f, const Theme& t, const text::Font& font,
                       const std::vector<Cell>& cs, const FigureLayout& layout) {
    const std::size_t n = f.panels.size();
    LegendRoom out{std::vector<float>(n, 0.0f), std::vector<double>(n, 0.0)};
    for (std::size_t i = 0; i < n; ++i) {
        const Panel& p = f.panels[i];
        if (!p.legend || !p.legend_moves) continue;
        const std::vector<LegendEntry> entries = legend_entries(p);
        if (entries.empty()) continue;
        out.share[i] =
            legend_hidden_share(font, t, p, layout.panels[i], legend_shape(font, t, entries).size);
        out.below[i] =
            legend_shape(font, t, entries, cs[i].plot.w()).size.y + below_legend_gap(t) + 2;
    }
    return out;
}

/// The cells and layout of a figure. A moving legend goes below its axes where every corner
/// hides more than kLegendInsideShare of the data (or a note), its row giving up the height;
/// then, in such a row, every other legend that hides any data in its best corner (on the
/// narrowed layout) and fits the room goes below too.
std::pair<std::vector<Cell>, FigureLayout> full_layout(const Figure& f, const Theme& t,
                                                       const text::Font& font, int width,
                                                       int height) {
    std::vector<Cell> cs = cells(f, t, width, height);
    FigureLayout out = layout_in_cells(f, t, cs);
    const std::size_t n = f.panels.size();
    const LegendRoom first = legend_room(f, t, font, cs, out);
    std::vector<float> room(n, 0.0f);
    // not where the legend would take more than kLegendMostBelow of the plot's height (a small
    // figure): it stays inside
    for (std::size_t i = 0; i < n; ++i)
        if (first.share[i] > kLegendInsideShare &&
            first.below[i] <= kLegendMostBelow * cs[i].plot.h())
            room[i] = first.below[i];
    if (std::all_of(room.begin(), room.end(), [](float w) { return w == 0; })) return {cs, out};
    cs = cells(f, t, width, height, room);
    out = layout_in_cells(f, t, cs);
    const LegendRoom second = legend_room(f, t, font, cs, out);
    const int cols = grid_shape(static_cast<int>(n), f.rows, f.columns).second;
    for (std::size_t i = 0; i < n; ++i) {
        bool below = room[i] > 0;
        if (!below && second.share[i] > 0) {
            const std::size_t row = i / static_cast<std::size_t>(cols);
            float row_room = 0;
            for (std::size_t j = row * cols; j < std::min(n, (row + 1) * cols); ++j)
                row_room = std::max(row_room, room[j]);
            below = second.below[i] <= row_room;
        }
        out.panels[i].legend_outside = below;
    }
    return {cs, out};
}

}  // namespace

FigureLayout layout_figure(const Figure& f, const Theme& t, const text::Font& font, int width,
                           int height) {
    return full_layout(f, t, font, width, height).second;
}

FigureLayout draw_figure(const Figure& f, const Theme& t, render::Canvas& canvas, int width,
                         int height, const DrawParts& parts) {
    const text::Font& font = canvas.font();
    std::pair<std::vector<Cell>, FigureLayout> laid = full_layout(f, t, font, width, height);
    const std::vector<Cell> cs = std::move(laid.first);
    FigureLayout layout = std::move(laid.second);
    const Metrics m = metrics(f, t, static_cast<float>(width));
    const Painter d{canvas, t, font, &layout.texts, -1, 0};

    canvas.clear(t.background);
    std::size_t line_points = 0;  // the series' points, each with its run's two end copies
    for (const Panel& p : f.panels)
        for (const Series& ser : p.series) line_points += ser.points.size() + 3;
    canvas.reserve_line_points(line_points + 4096);  // + axes, ticks, legends, arrows
    Scratch scratch;
    bool chunked = false;
    for (const Panel& p : f.panels)
        for (const Series& ser : p.series) chunked |= ser.chunk >= 0;
    float y = m.margin;
    if (chunked && !parts.under) {
        // the titles belong to the under pass
    } else if (!f.title.empty()) {
        y += t.title_size;
        d.text(LaidText::Kind::title, f.title, {m.margin, y}, t.title_size, HAlign::left,
               VAlign::baseline, t.text);
        y += t.title_size * 0.35f;
    }
    if (!f.subtitle.empty() && (!chunked || parts.under)) {
        y += t.subtitle_size;
        d.text(LaidText::Kind::subtitle, f.subtitle, {m.margin, y}, t.subtitle_size, HAlign::left,
               VAlign::baseline, t.muted);
    }
    const auto under_pass = [&](std::size_t i) {
        d.panel = static_cast<int>(i);
        draw_panel_under(d, f.panels[i], layout.panels[i], chunked, scratch);
    };
    // the density panels share one colour scale: the most springs in a pixel of any of them;
    // each is binned once
    std::vector<DensityGrid> densities(f.panels.size());
    std::uint32_t density_max = 0;
    for (std::size_t i = 0; i < f.panels.size(); ++i)
        if (f.panels[i].density && (parts.over || !chunked)) {
            densities[i] = density_grid(*f.panels[i].density, layout.panels[i], canvas.scale());
            density_max = std::max(density_max, densities[i].max_count);
        }
    const auto over_pass = [&](std::size_t i) {
        d.panel = static_cast<int>(i);
        draw_panel_over(d, f.panels[i], layout.panels[i], cs[i], m, chunked, scratch, &densities[i],
                        density_max);
    };
    if (!chunked) {
        for (std::size_t i = 0; i < f.panels.size(); ++i) under_pass(i), over_pass(i);
        return layout;
    }
    if (parts.under)
        for (std::size_t i = 0; i < f.panels.size(); ++i) under_pass(i);
    // the pieces in chunk order, then panel and series order
    std::vector<std::tuple<int, std::size_t, std::size_t>> pieces;
    for (std::size_t i = 0; i < f.panels.size(); ++i)
        for (std::size_t k = 0; k < f.panels[i].series.size(); ++k) {
            const int c = f.panels[i].series[k].chunk;
            if (c >= parts.chunks_from && c < parts.chunks_to) pieces.emplace_back(c, i, k);
        }
    std::sort(pieces.begin(), pieces.end());
    for (const auto& [c, i, k] : pieces)
        draw_series(canvas, f.panels[i].series[k], layout.panels[i], scratch);
    if (parts.over)
        for (std::size_t i = 0; i < f.panels.size(); ++i) over_pass(i);
    return layout;
}

}  // namespace phasespace::plot

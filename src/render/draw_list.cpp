#include "render/draw_list.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "core/error.h"
#include "render/path.h"

namespace phasespace::render {

namespace {

constexpr float merge_distance = 0.5f;  // output px: closer points are merged

bool opaque(std::uint32_t packed) { return (packed >> 24) == 255; }

}  // namespace

io::Rgba8 to_rgba8(Color c) {
    auto byte = [](float v) {
        return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
    };
    return {byte(c.r), byte(c.g), byte(c.b), byte(c.a)};
}

std::uint32_t pack(Color c) {
    const io::Rgba8 b = to_rgba8(c);
    return std::uint32_t{b.r} | std::uint32_t{b.g} << 8 | std::uint32_t{b.b} << 16 |
           std::uint32_t{b.a} << 24;
}

void DrawList::clear(Color background) {
    background_ = background;
    line_vertices_.clear();
    marker_vertices_.clear();
    text_vertices_.clear();
    commands_.clear();
    text_runs_.clear();
    regions_.clear();
    images_used_ = 0;
}

void DrawList::reserve_line_points(std::size_t points) {
    line_vertices_.reserve(line_vertices_.size() + points);
}

void DrawList::begin_region(glm::vec2 min, glm::vec2 max, RegionRaster raster) {
    const auto at = static_cast<int>(commands_.size());
    regions_.push_back({at, at, min * scale_, max * scale_, raster});
}

void DrawList::end_region() {
    if (!regions_.empty()) regions_.back().last = static_cast<int>(commands_.size());
}

void DrawList::add_polyline(std::span<const glm::vec2> points, std::span<const Color> colors,
                            Color uniform_color, const LineStyle& style) {
    const float s = scale_;
    const glm::vec4 line_style{0.5f * std::max(style.width, 0.0f) * s,
                               std::max(style.dash, 0.0f) * s, std::max(style.gap, 0.0f) * s,
                               static_cast<float>(static_cast<int>(style.cap))};
    for_each_finite_run(points, [&](std::size_t begin, std::size_t end) {
        add_run(points.subspan(begin, end - begin),
                colors.empty() ? colors : colors.subspan(begin, end - begin), uniform_color,
                line_style);
    });
}

/// One run of finite points, written straight into line_vertices_: v[first] is the adjacency
/// copy of the first vertex, the run's vertices follow from v[start], then the copy of the
/// last one.
void DrawList::add_run(std::span<const glm::vec2> points, std::span<const Color> colors,
                       Color uniform_color, glm::vec4 line_style) {
    const bool one_color = colors.empty();
    const std::uint32_t uniform_packed = pack(uniform_color);
    std::vector<LineVertex>& v = line_vertices_;
    const std::size_t first = v.size();
    const std::size_t start = first + 1;
    v.emplace_back();
    merge_close(points, scale_, merge_distance, v, [&](std::size_t k, glm::vec2 pos, float arc) {
        return LineVertex{pos, one_color ? uniform_packed : pack(colors[k]), arc, line_style};
    });
    v[first] = v[start];
    const std::span<LineVertex> run(v.data() + start, v.size() - start);
    if (simplify_tolerance_ > 0) {
        const bool run_one_color = one_color || uniform_colors(std::span<const LineVertex>(run));
        v.resize(start + simplify(run, simplify_tolerance_, run_one_color));
    }
    if (v.size() - start == 1) v.push_back(v.back());  // a dot: one zero-length segment
    bool all_opaque = opaque(uniform_packed);
    if (!one_color) {
        all_opaque = true;
        for (std::size_t k = start; k < v.size(); ++k)
            all_opaque = all_opaque && opaque(v[k].color);
    }
    v.push_back(v.back());
    const auto count = static_cast<int>(v.size() - first);
    const bool solid = line_style.z <= 0.0f && line_style.w == 0.0f;  // no gap, round caps
    commands_.push_back({all_opaque ? DrawKind::lines : DrawKind::translucent_lines,
                         static_cast<int>(first),
                         count,
                         {},
                         {},
                         {},
                         solid});
}

void DrawList::add_marker(glm::vec2 center, glm::vec2 half, MarkerShape shape, Color fill,
                          Color outline, float outline_width) {
    const float s = scale_;
    const auto first = static_cast<int>(marker_vertices_.size());
    marker_vertices_.push_back({center * s, half * s, pack(fill), pack(outline),
                                std::max(outline_width, 0.0f) * s,
                                static_cast<float>(static_cast<int>(shape))});
    commands_.push_back({DrawKind::markers, first, 1});
}

void DrawList::add_polygon(std::span<const glm::vec2> points, Color fill) {
    const float s = scale_;
    if (points.size() < 3) return;
    std::vector<LineVertex>& v = line_vertices_;
    const auto first = static_cast<int>(v.size());
    glm::vec2 lo{INFINITY, INFINITY}, hi{-INFINITY, -INFINITY};
    const std::uint32_t color = pack(fill);
    for (const glm::vec2& q : points) {
        if (!std::isfinite(q.x) || !std::isfinite(q.y)) continue;
        const glm::vec2 p = q * s;
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
        v.push_back({p, color, 0.0f, glm::vec4(0.0f)});
    }
    const auto count = static_cast<int>(v.size()) - first;
    if (count < 3) {
        v.resize(static_cast<std::size_t>(first));
        return;
    }
    // The closed outline as a strip with adjacency: last, 0, 1, ..., last, 0, 1.
    const auto fan = static_cast<std::size_t>(first);
    const auto n = static_cast<std::size_t>(count);
    v.reserve(v.size() + n + 3 + 4);  // no reallocation below
    v.push_back(v[fan + n - 1]);
    for (std::size_t k = 0; k < n; ++k) v.push_back(v[fan + k]);
    v.push_back(v[fan]);
    v.push_back(v[fan + 1]);
    // The cover quad, beyond the edge fringe.
    const glm::vec2 a = lo - 2.0f, b = hi + 2.0f;
    for (glm::vec2 p : {a, glm::vec2{b.x, a.y}, glm::vec2{a.x, b.y}, b}) {
        v.push_back({p, color, 0.0f, glm::vec4(0.0f)});
    }
    commands_.push_back({DrawKind::polygon, first, count, fill, a, b});
}

void DrawList::add_text(const text::Font& font, std::string_view markup, glm::vec2 anchor,
                        const text::TextStyle& style, Color color) {
    const float s = scale_;
    text::TextStyle scaled = style;
    scaled.size_px = style.size_px * s;
    const std::vector<text::GlyphQuad> quads = font.layout(markup, anchor * s, scaled);
    if (quads.empty()) return;
    const auto first = static_cast<int>(text_vertices_.size());
    const std::uint32_t packed = pack(color);
    for (const text::GlyphQuad& q : quads) {
        const float ppu = font.sdf_px_per_unit(q.size_px > 0 ? q.size_px : scaled.size_px);
        for (int k : {0, 1, 2, 0, 2, 3}) {
            text_vertices_.push_back({q.pos[k], q.uv[k], packed, ppu});
        }
    }
    commands_.push_back({DrawKind::text, first, static_cast<int>(text_vertices_.size()) - first});
    text_runs_.push_back({std::string(markup), anchor * s, scaled, color});
}

io::Image& DrawList::add_image(glm::vec2 min, glm::vec2 max, int width, int height) {
    if (width <= 0 || height <= 0) throw InvalidInput("an image needs at least one pixel");
    if (images_used_ == images_.size()) images_.emplace_back();
    io::Image& image = images_[images_used_];
    if (image.width() != width || image.height() != height)
        image = io::Image(width, height, io::Uninitialized{});
    const glm::vec2 lo = glm::min(min, max) * scale_, hi = glm::max(min, max) * scale_;
    commands_.push_back({DrawKind::image, static_cast<int>(images_used_), 1, {}, lo, hi});
    ++images_used_;
    return image;
}

namespace {

/// The reach of every pixel a draw command can touch, as float corners (lo > hi: none).
struct Reach {
    glm::vec2 lo{INFINITY, INFINITY}, hi{-INFINITY, -INFINITY};
    void add(glm::vec2 p, glm::vec2 reach) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;
        lo = glm::min(lo, p - reach);
        hi = glm::max(hi, p + reach);
    }
    /// Widened by 2 px, rounded out and clamped to width x height.
    PixelRect rect(int width, int height) const {
        if (lo.x > hi.x) return {};
        const auto cx = [&](float x) {
            return static_cast<int>(std::clamp(x, 0.0f, static_cast<float>(width)));
        };
        const auto cy = [&](float y) {
            return static_cast<int>(std::clamp(y, 0.0f, static_cast<float>(height)));
        };
        return {cx(std::floor(lo.x - 2)), cy(std::floor(lo.y - 2)), cx(std::ceil(hi.x + 2)),
                cy(std::ceil(hi.y + 2))};
    }
};

std::int64_t area(const PixelRect& r) {
    return r.empty() ? 0 : std::int64_t{r.x1 - r.x0} * (r.y1 - r.y0);
}

/// Adds what command `c` can touch to `reach`: miter joins reach r / cos(turn / 2) <= sqrt(2) r
/// (sharper turns get round joins), square caps half a width past the end point: 2 r covers
/// both; a marker's quad is its half size, outline and margin.
void add_command_reach(const DrawList& list, const DrawCommand& c, float aa_margin, Reach& reach) {
    const auto from = static_cast<std::size_t>(c.first);
    const auto to = from + static_cast<std::size_t>(c.count);
    switch (c.kind) {
        case DrawKind::lines:
        case DrawKind::translucent_lines:
            for (std::size_t i = from; i < to && i < list.line_vertices().size(); ++i) {
                const LineVertex& v = list.line_vertices()[i];
                reach.add(v.pos, glm::vec2(2 * (v.style.x + aa_margin)));
            }
            break;
        case DrawKind::markers:
            for (std::size_t i = from; i < to && i < list.marker_vertices().size(); ++i) {
                const MarkerVertex& m = list.marker_vertices()[i];
                reach.add(m.center, m.half + glm::vec2(m.outline_width + 2 * aa_margin));
            }
            break;
        case DrawKind::text:
            for (std::size_t i = from; i < to && i < list.text_vertices().size(); ++i)
                reach.add(list.text_vertices()[i].pos, glm::vec2(aa_margin));
            break;
        case DrawKind::polygon:
            reach.add(c.lo, glm::vec2(aa_margin));
            reach.add(c.hi, glm::vec2(aa_margin));
            break;
        case DrawKind::image:
            reach.add(c.lo, glm::vec2(0));
            reach.add(c.hi, glm::vec2(0));
            break;
    }
}

/// A hash of what command `c` draws (DrawList::prints): 8 bytes at a time (vertices are 24
/// or 32 bytes), each word mixed in (splitmix64's finaliser), so that a top pass of a million
/// vertices hashes in milliseconds.
std::uint64_t command_hash(const DrawList& list, const DrawCommand& c) {
    std::uint64_t hash = 0x9e3779b97f4a7c15ull;
    const auto add = [&hash](const void* data, std::size_t n) {
        const auto* b = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < n; i += 8) {
            std::uint64_t word = 0;
            std::memcpy(&word, b + i, std::min<std::size_t>(8, n - i));
            std::uint64_t z = hash ^ (word + 0x9e3779b97f4a7c15ull + (hash << 6));
            z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
            z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
            hash = z ^ (z >> 31);
        }
    };
    add(&c.kind, sizeof c.kind), add(&c.count, sizeof c.count);
    add(&c.color, sizeof c.color), add(&c.lo, sizeof c.lo), add(&c.hi, sizeof c.hi);
    add(&c.solid, sizeof c.solid);
    const auto from = static_cast<std::size_t>(c.first);
    // vertices [from, from + n) of `v`, clamped to it
    const auto range = [&](const auto& v, std::size_t n) {
        const std::size_t a = std::min(from, v.size()), b = std::min(from + n, v.size());
        add(v.data() + a, (b - a) * sizeof v[0]);
    };
    const auto count = static_cast<std::size_t>(c.count);
    switch (c.kind) {
        case DrawKind::lines:
        case DrawKind::translucent_lines:
            range(list.line_vertices(), count);
            break;
        case DrawKind::markers:
            range(list.marker_vertices(), count);
            break;
        case DrawKind::text:
            range(list.text_vertices(), count);
            break;
        case DrawKind::polygon:  // the fan, the outline strip (count + 3) and the cover quad (4)
            range(list.line_vertices(), 2 * count + 7);
            break;
        case DrawKind::image:  // its pixels: a density's image changes, not its quad
            if (from < list.images().size()) {
                const io::Image& image = list.images()[from];
                const int size[2] = {image.width(), image.height()};
                add(size, sizeof size);
                add(image.bytes().data(), image.bytes().size());
            }
            break;
    }
    return hash;
}

}  // namespace

std::vector<PixelRect> merge_rects(std::vector<PixelRect> rects, std::size_t at_most) {
    std::erase_if(rects, [](const PixelRect& r) { return r.empty(); });
    while (rects.size() > 1) {
        std::int64_t best = 0;  // the least growth of a union (< 0: the two overlap)
        std::size_t bi = 0, bj = 0;
        for (std::size_t i = 0; i < rects.size(); ++i)
            for (std::size_t j = i + 1; j < rects.size(); ++j) {
                const std::int64_t growth =
                    area(rects[i].united(rects[j])) - area(rects[i]) - area(rects[j]);
                if ((i == 0 && j == 1) || growth < best) best = growth, bi = i, bj = j;
            }
        if (best > 32 * 32 && rects.size() <= at_most) break;
        rects[bi] = rects[bi].united(rects[bj]);
        rects.erase(rects.begin() + static_cast<std::ptrdiff_t>(bj));
    }
    return rects;
}

std::vector<DrawPrint> DrawList::prints(int width, int height, float aa_margin) const {
    std::vector<DrawPrint> out;
    out.reserve(commands_.size());
    for (const DrawCommand& c : commands_) {
        Reach reach;
        add_command_reach(*this, c, aa_margin, reach);
        out.push_back({command_hash(*this, c), reach.rect(width, height)});
    }
    return out;
}

PixelRect DrawList::bounds(int width, int height, float aa_margin) const {
    Reach reach;
    for (const DrawCommand& c : commands_) add_command_reach(*this, c, aa_margin, reach);
    return reach.rect(width, height);
}

std::vector<PixelRect> DrawList::rects(int width, int height, float aa_margin) const {
    constexpr std::size_t kMaxApart = 64;
    if (commands_.size() > kMaxApart) {
        const PixelRect all = bounds(width, height, aa_margin);
        return all.empty() ? std::vector<PixelRect>{} : std::vector<PixelRect>{all};
    }
    std::vector<PixelRect> out;
    for (const DrawCommand& c : commands_) {
        Reach reach;
        add_command_reach(*this, c, aa_margin, reach);
        const PixelRect r = reach.rect(width, height);
        if (!r.empty()) out.push_back(r);
    }
    return merge_rects(std::move(out));
}

std::uint64_t DrawList::hash() const {
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the bytes
    const auto add = [&h](const void* data, std::size_t n) {
        const auto* b = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
    };
    add(&background_, sizeof background_);
    add(line_vertices_.data(), line_vertices_.size() * sizeof(LineVertex));
    add(marker_vertices_.data(), marker_vertices_.size() * sizeof(MarkerVertex));
    add(text_vertices_.data(), text_vertices_.size() * sizeof(TextVertex));
    for (const DrawCommand& c : commands_) {
        add(&c.kind, sizeof c.kind), add(&c.first, sizeof c.first);
        add(&c.count, sizeof c.count), add(&c.color, sizeof c.color);
        add(&c.lo, sizeof c.lo), add(&c.hi, sizeof c.hi);
    }
    for (const io::Image& image : images()) {
        const int size[2] = {image.width(), image.height()};
        add(size, sizeof size);
        add(image.bytes().data(), image.bytes().size());
    }
    return h;
}

}  // namespace phasespace::render

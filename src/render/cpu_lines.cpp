#include "render/cpu_lines.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <glm/geometric.hpp>

#include "core/error.h"
#include "core/parallel.h"

namespace phasespace::render {

namespace {

/// floor(v) clamped to [lo, hi] (lo for NaN), without overflowing the cast.
int clamp_floor(float v, int lo, int hi) {
    if (!(v >= static_cast<float>(lo))) return lo;
    if (v >= static_cast<float>(hi)) return hi;
    return static_cast<int>(std::floor(v));
}

float cross(glm::vec2 p, glm::vec2 q) { return p.x * q.y - p.y * q.x; }

/// The bisector of the joint prev -> b -> next, as polyline.geom's miter() decides it: false
/// where that shader gives the joint a round-join overlap instead (turn of 90 degrees or more,
/// a neighbour too short, a zero-length neighbour). `mu` is the unit direction of the bisector
/// line through b; the segment after the joint holds the pixels p with
/// side * cross(mu, p - b) >= 0, the one before it the others. Both segments at a joint call
/// this with the same three points, so they get the same line bit for bit.
bool bisector(glm::vec2 prev, glm::vec2 b, glm::vec2 next, float r, glm::vec2& mu, float& side) {
    const glm::vec2 d0 = b - prev, d1 = next - b;
    const float l0 = glm::length(d0), l1 = glm::length(d1);
    if (l0 <= 0.0f || l1 <= 0.0f) return false;
    const glm::vec2 t0 = d0 / l0, t1 = d1 / l1;
    const float c = glm::dot(t0, t1);
    if (c <= 0.0f) return false;
    const glm::vec2 m = glm::vec2(-t0.y, t0.x) + glm::vec2(-t1.y, t1.x);
    mu = m / glm::length(m);
    const float cut = r * std::abs(t0.x * t1.y - t0.y * t1.x) / (1.0f + c);
    if (cut > 0.5f * std::min(l0, l1)) return false;
    side = cross(mu, next - b) >= 0.0f ? 1.0f : -1.0f;
    return true;
}

struct Rgb {
    float r, g, b;
};
Rgb unpack(std::uint32_t c) {
    return {static_cast<float>(c & 255u), static_cast<float>(c >> 8 & 255u),
            static_cast<float>(c >> 16 & 255u)};
}

// Eight pixels at a time in GCC's vector extensions (AVX registers with -march=native, pairs
// of SSE ones otherwise), without branches: a lane outside the line gets alpha 0, which
// leaves its pixel's bytes as they are.
constexpr int lanes = 8;
using Floats = float __attribute__((vector_size(4 * lanes)));
using Ints = std::int32_t __attribute__((vector_size(4 * lanes)));
using Words = std::uint32_t __attribute__((vector_size(4 * lanes)));

Floats splat(float f) { return Floats{} + f; }
Floats min(Floats p, Floats q) { return p < q ? p : q; }
Floats max(Floats p, Floats q) { return p > q ? p : q; }
Floats sqrt(Floats p) {
    Floats out;
    for (int k = 0; k < lanes; ++k) out[k] = std::sqrt(p[k]);  // vsqrtps (-fno-math-errno)
    return out;
}

/// "Over" of opaque colour (r, g, b: 0-255) with coverage `alpha` onto premultiplied RGBA8
/// pixels, rounded to nearest.
Words blend(Words dst, Floats alpha, Floats r, Floats g, Floats b) {
    auto channel = [&](int shift, Floats src) {
        const Floats d = __builtin_convertvector((dst >> shift) & 255u, Floats);
        const Ints out = __builtin_convertvector(d + (src - d) * alpha + 0.5f, Ints);
        return __builtin_convertvector(out, Words) << shift;
    };
    return channel(0, r) | channel(8, g) | channel(16, b) | channel(24, splat(255.0f));
}

/// One segment a-b of a polyline, set up for shading: its frame, colours and joint cuts.
struct Segment {
    glm::vec2 a, b, t;  // end points, unit direction (x axis when zero-length)
    float len, half, r, inv_len;
    // Gentle joints are cut on their bisector (see bisector()); caps, sharp turns and short
    // neighbours overlap as round joins, as in polyline.geom.
    bool cut0, cut1;
    glm::vec2 mu0, mu1;
    float side0, side1;
    Rgb c0;
    float dr, dg, db;
    bool ramp;
    bool across_x, across_y;
    float inv_tx, inv_ty;
};

/// The joint at a segment's far end, carried to the next entry of a band: when that is the
/// following segment its joint at a is this one, taken over rather than computed again.
struct Joint {
    std::size_t segment = 0;
    bool cut = false;
    glm::vec2 mu{};
    float side = 0;
};

[[gnu::always_inline]] inline Segment set_up(std::span<const LineVertex> v, std::size_t i,
                                             Joint& last) {
    Segment s;
    const LineVertex& va = v[i];
    const LineVertex& vb = v[i + 1];
    s.a = va.pos, s.b = vb.pos;
    const glm::vec2 d = s.b - s.a;
    s.len = glm::length(d);
    s.t = s.len > 0.0f ? d / s.len : glm::vec2(1.0f, 0.0f);
    s.half = va.style.x, s.r = s.half + 0.5f;
    s.mu0 = {}, s.mu1 = {};
    s.side0 = 0, s.side1 = 0;
    s.cut0 = false;
    if (i == last.segment + 1) {
        s.cut0 = last.cut, s.mu0 = last.mu, s.side0 = last.side;
    } else {
        s.cut0 = v[i - 1].pos != s.a && bisector(v[i - 1].pos, s.a, s.b, s.r, s.mu0, s.side0);
    }
    s.cut1 = v[i + 2].pos != s.b && bisector(s.a, s.b, v[i + 2].pos, s.r, s.mu1, s.side1);
    last = {i, s.cut1, s.mu1, s.side1};
    s.c0 = unpack(va.color);
    const Rgb c1 = unpack(vb.color);
    s.dr = c1.r - s.c0.r, s.dg = c1.g - s.c0.g, s.db = c1.b - s.c0.b;
    s.ramp = va.color != vb.color;
    s.inv_len = s.len > 0.0f ? 1.0f / s.len : 0.0f;
    s.across_x = std::abs(s.t.x) > 1e-6f, s.across_y = std::abs(s.t.y) > 1e-6f;
    s.inv_tx = s.across_x ? 1.0f / s.t.x : 0.0f;
    s.inv_ty = s.across_y ? 1.0f / s.t.y : 0.0f;
    return s;
}

/// The range [lo, hi] of X = x - a.x in the row dy = y - a.y where the pixel centres lie in
/// the segment's rectangle u in [-r, len + r], |v| <= r (u along it from a, v across):
/// t.x X + t.y dy in [-r, len + r] and t.x dy - t.y X in [-r, r]. False: none do.
[[gnu::always_inline]] inline bool row_extent(const Segment& s, float dy, float& lo, float& hi) {
    const glm::vec2 t = s.t;
    const float r = s.r, len = s.len;
    lo = -INFINITY, hi = INFINITY;
    if (s.across_x) {
        const float e0 = (-r - t.y * dy) * s.inv_tx, e1 = (len + r - t.y * dy) * s.inv_tx;
        lo = std::max(lo, std::min(e0, e1));
        hi = std::min(hi, std::max(e0, e1));
    } else if (std::abs(t.y * dy - 0.5f * len) > 0.5f * len + r) {
        return false;
    }
    if (s.across_y) {
        const float e0 = (t.x * dy + r) * s.inv_ty, e1 = (t.x * dy - r) * s.inv_ty;
        lo = std::max(lo, std::min(e0, e1));
        hi = std::min(hi, std::max(e0, e1));
    } else if (std::abs(t.x * dy) > r) {
        return false;
    }
    return true;
}

/// Blends the segment into the pixels [x_lo, x_hi] of `row` (pixel centre height py), a lane
/// group at a time; lanes past x_hi get alpha 0, and past the row's end are not touched.
[[gnu::always_inline]] inline void shade_row(const Segment& s, std::uint8_t* row, int x_lo,
                                             int x_hi, float py, int width) {
    const glm::vec2 a = s.a, b = s.b, t = s.t;
    const float dy = py - a.y, dy1 = py - b.y;
    Floats lane_px;
    for (int k = 0; k < lanes; ++k) lane_px[k] = static_cast<float>(k) + 0.5f;
    for (int x0 = x_lo; x0 <= x_hi; x0 += lanes) {
        const Floats px = lane_px + static_cast<float>(x0);
        const Floats dx = px - a.x;
        const Floats u = t.x * dx + t.y * dy;
        const Floats w = t.x * dy - t.y * dx;
        const Floats cu = min(max(u, splat(0.0f)), splat(s.len));
        const Floats du = u - cu;
        const Floats dist = sqrt(du * du + w * w);
        Floats alpha = min(dist + 0.5f, splat(s.half)) - max(dist - 0.5f, splat(-s.half));
        alpha = min(max(alpha, splat(0.0f)), splat(1.0f));
        Ints inside = px < static_cast<float>(x_hi + 1);
        if (s.cut0) inside &= s.side0 * (s.mu0.x * dy - s.mu0.y * (px - a.x)) >= 0.0f;
        if (s.cut1) inside &= s.side1 * (s.mu1.x * dy1 - s.mu1.y * (px - b.x)) < 0.0f;
        alpha = inside ? alpha : splat(0.0f);
        Floats cr = splat(s.c0.r), cg = splat(s.c0.g), cb = splat(s.c0.b);
        if (s.ramp) {
            const Floats f = cu * s.inv_len;
            cr += s.dr * f, cg += s.dg * f, cb += s.db * f;
        }
        std::uint8_t* p = row + static_cast<std::size_t>(x0) * 4;
        if (x0 + lanes <= width) {
            Words dst;
            std::memcpy(&dst, p, sizeof dst);
            dst = blend(dst, alpha, cr, cg, cb);
            std::memcpy(p, &dst, sizeof dst);
        } else {  // the row's own pixels only
            Words dst{};
            const auto n = static_cast<std::size_t>(width - x0) * 4;
            std::memcpy(&dst, p, n);
            dst = blend(dst, alpha, cr, cg, cb);
            std::memcpy(p, &dst, n);
        }
    }
}

}  // namespace

void CpuLines::draw(std::span<const LineVertex> v, std::span<const LineRange> lines,
                    std::span<std::uint8_t> pixels, int width, int height, int threads) {
    if (width <= 0 || height <= 0 || lines.empty()) return;
    if (pixels.size() < static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4) {
        throw Error("CpuLines::draw: the pixels are fewer than width x height");
    }
    const int band_count = (height + band_rows - 1) / band_rows;

    // Bins: each band's segments in draw order (a counting sort: count, offsets, fill).
    auto rows_of = [&](std::size_t i, int& lo, int& hi) {
        const glm::vec2 a = v[i].pos, b = v[i + 1].pos;
        const float r = v[i].style.x + 0.5f;
        const float x0 = std::min(a.x, b.x) - r, x1 = std::max(a.x, b.x) + r;
        const float y0 = std::min(a.y, b.y) - r, y1 = std::max(a.y, b.y) + r;
        if (!(x1 >= 0.0f && x0 < static_cast<float>(width) && y1 >= 0.0f &&
              y0 < static_cast<float>(height))) {
            return false;  // off the frame, or not finite
        }
        // Ends 1e18 px away or more: the squared length may overflow a float, which leaves
        // the GL shaders a degenerate quad; not drawn here either.
        if (!(std::max({std::abs(a.x), std::abs(a.y), std::abs(b.x), std::abs(b.y)}) < 1e18f))
            return false;
        lo = clamp_floor(y0, 0, height - 1);
        hi = clamp_floor(y1, 0, height - 1);
        return true;
    };
    auto for_each_segment = [&](auto&& visit) {
        for (const LineRange& range : lines) {
            for (std::size_t i = range.first + 1; i + 2 < range.first + range.count; ++i) {
                int lo = 0, hi = 0;
                if (rows_of(i, lo, hi)) visit(static_cast<std::uint32_t>(i), lo, hi);
            }
        }
    };
    bin_start_.assign(static_cast<std::size_t>(band_count) + 1, 0);
    for_each_segment([&](std::uint32_t, int lo, int hi) {
        for (int b = lo / band_rows; b <= hi / band_rows; ++b)
            ++bin_start_[static_cast<std::size_t>(b) + 1];
    });
    for (std::size_t b = 1; b < bin_start_.size(); ++b) bin_start_[b] += bin_start_[b - 1];
    entries_.resize(bin_start_.back());
    {
        std::vector<std::uint32_t> fill(bin_start_.begin(), bin_start_.end() - 1);
        for_each_segment([&](std::uint32_t i, int lo, int hi) {
            for (int b = lo / band_rows; b <= hi / band_rows; ++b)
                entries_[fill[static_cast<std::size_t>(b)]++] = i;
        });
    }

    const std::size_t row_bytes = static_cast<std::size_t>(width) * 4;
    auto draw_band = [&](int band) {
        const int band_y0 = band * band_rows;
        const int band_y1 = std::min(height, band_y0 + band_rows);
        const std::uint32_t end = bin_start_[static_cast<std::size_t>(band) + 1];
        Joint last;
        for (std::uint32_t e = bin_start_[static_cast<std::size_t>(band)]; e < end; ++e) {
            if (e + 8 < end) {  // the vertices of a segment a few ahead: misses, otherwise
                const LineVertex* ahead = &v[entries_[e + 8]];
                __builtin_prefetch(ahead - 1);
                __builtin_prefetch(ahead + 2);
            }
            const Segment s = set_up(v, entries_[e], last);
            // Rows of the capsule's box in this band.
            const int y_lo =
                std::max(band_y0, clamp_floor(std::min(s.a.y, s.b.y) - s.r, 0, height - 1));
            const int y_hi =
                std::min(band_y1 - 1, clamp_floor(std::max(s.a.y, s.b.y) + s.r, 0, height - 1));
            for (int y = y_lo; y <= y_hi; ++y) {
                const float py = static_cast<float>(y) + 0.5f;
                float lo = 0, hi = 0;
                if (!row_extent(s, py - s.a.y, lo, hi)) continue;
                const int x_lo = clamp_floor(s.a.x + lo - 0.5f, 0, width - 1);
                const int x_hi = clamp_floor(s.a.x + hi + 0.5f, -1, width - 1);
                std::uint8_t* row =
                    pixels.data() + static_cast<std::size_t>(height - 1 - y) * row_bytes;
                shade_row(s, row, x_lo, x_hi, py, width);
            }
        }
    };

    const int n = entries_.size() < 2048 ? 1 : std::min(core::thread_count(threads), band_count);
    core::parallel_for(static_cast<std::size_t>(band_count), n,
                       [&](std::size_t band) { draw_band(static_cast<int>(band)); });
}

}  // namespace phasespace::render

#include "analysis/geometry.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

namespace phasespace::analysis {

using glm::dvec2;

namespace {

/// Twice the signed area of the triangle (o, a, b): > 0 when b lies left of o -> a.
double cross(dvec2 o, dvec2 a, dvec2 b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

/// Andrew's monotone chain over `pts`, which it sorts and deduplicates in place.
std::vector<dvec2> monotone_chain(std::vector<dvec2>& pts) {
    std::sort(pts.begin(), pts.end(),
              [](dvec2 a, dvec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
    if (pts.size() < 3) return pts;
    std::vector<dvec2> h(2 * pts.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
        while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
        h[k++] = pts[i];
    }
    for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
        while (k >= t && cross(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
        h[k++] = pts[i - 1];
    }
    h.resize(k - 1);
    return h;
}

/// Below this many points the sort is cheap: no filter.
constexpr std::size_t kFilterFrom = 256;
/// Directions of the extreme points that span the filter polygon.
constexpr int kDirections = 16;

/// The Akl-Toussaint filter: the points of `at(0 .. n-1)` that may lie on their hull, i.e. all
/// but those strictly inside the polygon of their extreme points along kDirections directions
/// (scaled to their bounding box). That polygon's corners are input points, so a point inside
/// it lies inside the hull and is no corner of it; "strictly" is decided with an error bound on
/// the cross product (Shewchuk's orient2d bound, doubled), so rounding never drops a point on
/// the hull. Nothing when the points are few, not all finite, or their polygon is degenerate:
/// then every point is a candidate.
template <class At>
std::optional<std::vector<dvec2>> hull_candidates(std::size_t n, const At& at) {
    if (n < kFilterFrom) return std::nullopt;
    dvec2 lo = at(0), hi = lo;
    bool finite = true;
    for (std::size_t i = 0; i < n; ++i) {
        const dvec2 p = at(i);
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
        finite &= std::isfinite(p.x) && std::isfinite(p.y);
    }
    if (!finite || !(hi.x > lo.x) || !(hi.y > lo.y)) return std::nullopt;
    // in units of the box (u = x sx, w = y sy) the directions are evenly spread: the extreme
    // point along direction j + kHalf is the least along j
    constexpr int kHalf = kDirections / 2;
    const double sx = 1 / (hi.x - lo.x), sy = 1 / (hi.y - lo.y);
    std::array<double, kHalf> dx{}, dy{}, top{}, bottom{};
    std::array<std::size_t, kHalf> top_at{}, bottom_at{};
    for (int j = 0; j < kHalf; ++j) {
        const double a = std::numbers::pi * j / kHalf;
        dx[j] = std::cos(a) * sx, dy[j] = std::sin(a) * sy;
        top[j] = -std::numeric_limits<double>::infinity();
        bottom[j] = std::numeric_limits<double>::infinity();
    }
    // of every stride-th point only: any input points span a polygon inside the hull, and
    // those of 2^16 spread over the set a polygon nearly as large
    const std::size_t stride = std::max<std::size_t>(1, n >> 16);
    for (std::size_t i = 0; i < n; i += stride) {
        const dvec2 p = at(i);
        for (int j = 0; j < kHalf; ++j) {
            const double d = dx[j] * p.x + dy[j] * p.y;
            top_at[j] = d > top[j] ? i : top_at[j];
            top[j] = std::max(top[j], d);
            bottom_at[j] = d < bottom[j] ? i : bottom_at[j];
            bottom[j] = std::min(bottom[j], d);
        }
    }
    std::vector<dvec2> c;
    for (const std::size_t i : top_at) c.push_back(at(i));
    for (const std::size_t i : bottom_at) c.push_back(at(i));
    const std::vector<dvec2> poly = monotone_chain(c);
    if (poly.size() < 3) return std::nullopt;
    // the edges a -> a + e, padded to kDirections with copies of the last
    std::array<double, kDirections> ax{}, ay{}, ex{}, ey{};
    for (std::size_t k = 0; k < kDirections; ++k) {
        const std::size_t e = std::min(k, poly.size() - 1);
        const dvec2 a = poly[e], b = poly[e + 1 == poly.size() ? 0 : e + 1];
        ax[k] = a.x, ay[k] = a.y, ex[k] = b.x - a.x, ey[k] = b.y - a.y;
    }
    // a disk inside the polygon, in box units: around the mean of its corners, a millionth
    // short of the nearest edge (far above rounding), for a one-test answer for most points
    dvec2 mid{0, 0};
    for (const dvec2 a : poly) mid += dvec2{a.x * sx, a.y * sy};
    mid /= static_cast<double>(poly.size());
    double r = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < kDirections; ++k) {
        const dvec2 a{ax[k] * sx, ay[k] * sy}, e{ex[k] * sx, ey[k] * sy};
        r = std::min(r, (e.x * (mid.y - a.y) - e.y * (mid.x - a.x)) / std::hypot(e.x, e.y));
    }
    const double r2 = r > 0 ? r * r * (1 - 1e-6) : 0;
    constexpr double kBound = 2 * (3.0 + 16.0 * 0x1p-53) * 0x1p-53;
    std::vector<dvec2> out;
    for (std::size_t i = 0; i < n; ++i) {
        const dvec2 p = at(i);
        const double u = p.x * sx - mid.x, w = p.y * sy - mid.y;
        if (u * u + w * w < r2) continue;
        bool inside = true;
        for (std::size_t k = 0; k < kDirections; ++k) {
            const double left = ex[k] * (p.y - ay[k]), right = ey[k] * (p.x - ax[k]);
            inside &= left - right > kBound * (std::abs(left) + std::abs(right));
        }
        if (!inside) out.push_back(p);
    }
    return out;
}

}  // namespace

std::vector<dvec2> convex_hull(std::vector<dvec2> pts) {
    std::optional<std::vector<dvec2>> c =
        hull_candidates(pts.size(), [&](std::size_t i) { return pts[i]; });
    return monotone_chain(c ? *c : pts);
}

std::vector<dvec2> convex_hull(std::span<const double> x, std::span<const double> y) {
    assert(x.size() == y.size());
    auto at = [&](std::size_t i) { return dvec2{x[i], y[i]}; };
    std::optional<std::vector<dvec2>> c = hull_candidates(x.size(), at);
    if (!c) {
        c.emplace(x.size());
        for (std::size_t i = 0; i < x.size(); ++i) (*c)[i] = at(i);
    }
    return monotone_chain(*c);
}

double polygon_area(const std::vector<dvec2>& poly) {
    double a = 0;
    for (std::size_t i = 0; i < poly.size(); ++i) {
        const dvec2 p = poly[i], q = poly[(i + 1) % poly.size()];
        a += p.x * q.y - q.x * p.y;
    }
    return 0.5 * std::abs(a);
}

}  // namespace phasespace::analysis

#pragma once
// Polyline preparation stages: small functions over a point sequence, each taking what the one
// before it gives, as Agg's path converters are. The Canvas records a polyline as
//
//     for_each_finite_run -> merge_close (scaled to output px, arc lengths) -> simplify
//
// and lays the result out as a GL line strip with adjacency (canvas.cpp). clip_to_box is a
// stage of the same kind that the Canvas does not chain: cutting a line at the view would move
// the start of its dash pattern and round its end points anew, so the pixels would change, and
// the GL and CPU line paths already drop what lies outside the frame.
//
// The vertex stages are templates over any vertex type with `pos` (glm::vec2), `arc` (float)
// and `color` (packed RGBA8, std::uint32_t) members, so that the Canvas runs them in place on
// the vertices it uploads (LineVertex) and the tests on PathVertex.

#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

namespace phasespace::render {

/// The smallest vertex the stages work on.
struct PathVertex {
    glm::vec2 pos;        ///< px
    std::uint32_t color;  ///< straight-alpha RGBA8, r in the lowest byte
    float arc;            ///< arc length from the run's first vertex, px
};

template <class V>
concept PathVertexLike = requires(V v) {
    { v.pos } -> std::convertible_to<glm::vec2>;
    { v.arc } -> std::convertible_to<float>;
    { v.color } -> std::convertible_to<std::uint32_t>;
};

/// Calls run(begin, end) for each maximal run [begin, end) of `points` whose x and y are both
/// finite, in order. Non-finite points are dropped: a NaN in the middle splits the line in two.
template <class Run>
void for_each_finite_run(std::span<const glm::vec2> points, Run&& run) {
    const auto finite = [&](std::size_t k) {
        return std::isfinite(points[k].x) && std::isfinite(points[k].y);
    };
    std::size_t i = 0;
    while (i < points.size()) {
        while (i < points.size() && !finite(i)) ++i;
        std::size_t end = i;
        while (end < points.size() && finite(end)) ++end;
        if (end > i) run(i, end);
        i = end;
    }
}

/// Calls piece(points) for each part of the polyline `points` inside the box [lo, hi] (edges
/// included), in order: a segment that leaves the box is cut where it crosses the edge, and
/// one that comes back starts a new piece. Points must be finite (for_each_finite_run first).
void clip_to_box(std::span<const glm::vec2> points, glm::vec2 lo, glm::vec2 hi,
                 const std::function<void(std::span<const glm::vec2>)>& piece);

/// Appends to `out` the vertices make(k, pos, arc) of `points` (all finite) scaled by `scale`:
/// the first, then each one at least `distance` from the one kept before it, with `arc` the
/// length of the kept line so far. The last point is always kept, in place of the one kept
/// before it (unless that is the first) when the two are closer than `distance`, so that the
/// line ends exactly where it should.
template <PathVertexLike V, class Make>
void merge_close(std::span<const glm::vec2> points, float scale, float distance,
                 std::vector<V>& out, Make&& make) {
    if (points.empty()) return;
    const std::size_t start = out.size();
    glm::vec2 last = points[0] * scale;  // == out.back().pos, kept out of memory
    float arc = 0.0f;                    // == out.back().arc
    out.push_back(make(std::size_t{0}, last, arc));
    const std::size_t end = points.size();
    for (std::size_t k = 1; k < end; ++k) {
        const glm::vec2 p = points[k] * scale;
        const float d = glm::distance(p, last);
        if (d >= distance) {
            arc += d;
            last = p;
            out.push_back(make(k, p, arc));
        } else if (k == end - 1) {
            if (out.size() - start > 1) out.pop_back();
            out.push_back(make(k, p, out.back().arc + glm::distance(p, out.back().pos)));
        }
    }
}

/// Whether every vertex has the colour of the first.
template <PathVertexLike V>
bool uniform_colors(std::span<const V> vertices) {
    for (const V& v : vertices)
        if (v.color != vertices.front().color) return false;
    return true;
}

/// Drops vertices of `run` that lie within `tolerance` (px) of the chord that replaces them, in
/// order along it, with colours within one level of the ones interpolated along the arc; a
/// chord replaces at most 16 segments. The kept vertices move to the front; returns how many
/// are kept (the first and the last always are). `one_color`: every vertex of the run has the
/// same colour, which is then not compared.
template <PathVertexLike V>
std::size_t simplify(std::span<V> run, float tolerance, bool one_color) {
    constexpr std::size_t max_span = 16;
    auto fits = [&](std::size_t a, std::size_t c) {
        const glm::vec2 p = run[a].pos, chord = run[c].pos - p;
        const float length = glm::length(chord);
        const float arc = run[c].arc - run[a].arc;
        if (length <= 0 || arc <= 0) return false;
        for (std::size_t k = a + 1; k < c; ++k) {
            const glm::vec2 d = run[k].pos - p;
            if (std::abs(chord.x * d.y - chord.y * d.x) > tolerance * length) return false;
            const float along = glm::dot(chord, d) / length;
            if (along < 0 || along > length) return false;
            if (one_color) continue;
            const float f = (run[k].arc - run[a].arc) / arc;
            for (int shift = 0; shift < 32; shift += 8) {
                const float ca = static_cast<float>(run[a].color >> shift & 255u);
                const float cc = static_cast<float>(run[c].color >> shift & 255u);
                const float ck = static_cast<float>(run[k].color >> shift & 255u);
                if (std::abs(ca + (cc - ca) * f - ck) > 1.0f) return false;
            }
        }
        return true;
    };
    std::size_t kept = 0;  // run[0..kept] is the simplified line so far
    for (std::size_t a = 0; a + 1 < run.size();) {
        std::size_t e = a + 1;
        while (e + 1 < run.size() && e + 1 - a <= max_span && fits(a, e + 1)) ++e;
        run[++kept] = run[e];
        a = e;
    }
    return kept + 1;
}

}  // namespace phasespace::render

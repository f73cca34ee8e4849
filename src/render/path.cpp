#include "render/path.h"

#include <algorithm>

namespace phasespace::render {

namespace {

/// The part [t0, t1] of the segment a + t (b - a), t in [0, 1], inside the box (Liang-Barsky);
/// false when none is.
bool clip_segment(glm::vec2 a, glm::vec2 b, glm::vec2 lo, glm::vec2 hi, float& t0, float& t1) {
    const glm::vec2 d = b - a;
    t0 = 0.0f, t1 = 1.0f;
    // Each edge as p t <= q: the part of the line on the inner side of it.
    const float p[4] = {-d.x, d.x, -d.y, d.y};
    const float q[4] = {a.x - lo.x, hi.x - a.x, a.y - lo.y, hi.y - a.y};
    for (int k = 0; k < 4; ++k) {
        if (p[k] == 0.0f) {
            if (q[k] < 0.0f) return false;  // parallel to the edge and outside it
            continue;
        }
        const float t = q[k] / p[k];
        if (p[k] < 0.0f) {
            t0 = std::max(t0, t);
        } else {
            t1 = std::min(t1, t);
        }
    }
    return t0 <= t1;
}

glm::vec2 at(glm::vec2 a, glm::vec2 b, float t) {
    if (t == 0.0f) return a;
    if (t == 1.0f) return b;
    return a + t * (b - a);
}

}  // namespace

void clip_to_box(std::span<const glm::vec2> points, glm::vec2 lo, glm::vec2 hi,
                 const std::function<void(std::span<const glm::vec2>)>& piece) {
    std::vector<glm::vec2> current;
    const auto flush = [&] {
        if (!current.empty()) piece(current);
        current.clear();
    };
    const auto inside = [&](glm::vec2 p) {
        return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y;
    };
    if (points.size() == 1) {
        if (inside(points[0])) piece(points);
        return;
    }
    for (std::size_t k = 0; k + 1 < points.size(); ++k) {
        const glm::vec2 a = points[k], b = points[k + 1];
        float t0 = 0, t1 = 0;
        if (!clip_segment(a, b, lo, hi, t0, t1)) {
            flush();
            continue;
        }
        if (t0 > 0.0f) flush();  // a is outside: the line enters here
        if (current.empty()) current.push_back(at(a, b, t0));
        current.push_back(at(a, b, t1));
        if (t1 < 1.0f) flush();  // b is outside: the line leaves here
    }
    flush();
}

}  // namespace phasespace::render

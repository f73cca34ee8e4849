#pragma once
// Test curves shared by the render tests: six elliptical spirals of 300 points, widths 0.7 to
// 5.2 px, every other one with a colour ramp along it, drawn onto a Canvas.
#include <cmath>
#include <vector>

#include <glm/vec2.hpp>

#include "render/canvas.h"

namespace phasespace::render::test {

/// Draws the spirals around `centre`; k-th spiral's radius is 8 + step * k + growth * i at its
/// i-th point. `style` gives the dash and gap; width and colour are the spiral's own. Returns
/// each spiral's first point and width.
inline std::vector<std::pair<glm::vec2, float>> draw_spirals(Canvas& c, glm::vec2 centre,
                                                             float step, float growth,
                                                             LineStyle style = {}) {
    std::vector<std::pair<glm::vec2, float>> starts;
    for (int k = 0; k < 6; ++k) {
        const float fk = static_cast<float>(k);
        std::vector<glm::vec2> curve;
        std::vector<Color> ramp;
        for (int i = 0; i < 300; ++i) {
            const float fi = static_cast<float>(i);
            const float t = fi * 0.021f * (fk + 1), r = 8 + step * fk + growth * fi;
            curve.push_back(centre + glm::vec2(r * std::cos(t), 0.8f * r * std::sin(t)));
            ramp.push_back({fi / 300, 0.4f, 1 - fi / 300, 1});
        }
        style.width = 0.7f + 0.9f * fk;
        style.color = {0.1f * fk, 0.3f, 0.6f, 1};
        if (k % 2 == 0) {
            c.polyline(curve, style);
        } else {
            c.polyline(curve, ramp, style);
        }
        starts.push_back({curve.front(), style.width});
    }
    return starts;
}

}  // namespace phasespace::render::test

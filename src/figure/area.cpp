#include "figure/area.h"

#include <cassert>
#include <cmath>
#include <cstdio>
#include <vector>

#include "analysis/geometry.h"
#include "analysis/step_matrix.h"
#include "plot/theme.h"

namespace phasespace::figure {

void add_area_overlay(plot::Panel& p, const Samples& t, std::size_t n, const sim::Scheme& scheme,
                      double dt, const sim::Ensemble& start, plot::Color color,
                      const plot::Theme& theme) {
    assert(n >= 3);
    auto hull = [&](std::size_t s) {
        return analysis::convex_hull({t.q_row(s), n}, {t.v_row(s), n});
    };
    const std::vector<glm::dvec2> a = hull(0), b = hull(t.last());
    const double ratio = analysis::polygon_area(b) / analysis::polygon_area(a);
    p.fills.push_back({a, plot::with_alpha(theme.muted, 0.18f),
                       render::LineStyle{.width = 1.5f, .color = theme.muted}});
    p.fills.push_back(
        {b, plot::with_alpha(color, 0.3f), render::LineStyle{.width = 2, .color = color}});
    const double det =
        analysis::analyse_step(scheme, dt, start.m[0], start.k[0], start.c[0]).determinant;
    char buf[160];
    std::snprintf(buf, sizeof buf, "area \u00d7 %.3f  (det M^{n} = %.3f)", ratio,
                  std::pow(det, static_cast<double>(t.step(t.last()))));
    p.notes.push_back({buf,
                       {0.03, 0.04 + 0.07 * static_cast<double>(p.notes.size())},
                       false,
                       text::HAlign::left,
                       text::VAlign::top,
                       color,
                       0});
}

}  // namespace phasespace::figure

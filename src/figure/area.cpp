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
    std::vector<glm::dvec2> a, b;
    for (std::size_t i = 0; i < n; ++i) {
        a.push_back({t.q(i, 0), t.v(i, 0)});
        b.push_back({t.q(i, t.last()), t.v(i, t.last())});
    }
    a = analysis::convex_hull(a), b = analysis::convex_hull(b);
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

#include "figure/stability_panel.h"

#include <cmath>

#include "analysis/stability.h"
#include "figure/schemes.h"
#include "sim/registry.h"

namespace phasespace::figure {
namespace {

/// Markers at z = +-i omega dt of every spring (k, m) of the scene at every dt.
plot::Markers spring_markers(const scene::Scene& s, const plot::Theme& theme) {
    plot::Markers mk;
    for (double dt : s.sim.dt)
        for (double k : s.model.k)
            for (double m : s.model.m) {
                const double w = std::sqrt(k / m) * dt;
                mk.points.push_back({0, w});
                mk.points.push_back({0, -w});
            }
    mk.style = {render::MarkerShape::diamond, 14, theme.text, theme.background, 1.5f};
    mk.label = "\\pm i\\omega\\Delta t";
    return mk;
}

}  // namespace

plot::Panel stability_panel(const scene::Scene& s, const PanelInstance& in,
                            const plot::Theme& theme) {
    const scene::Panel& spec = in.spec;
    plot::Panel p = titled_panel(in, "Re(\\lambda\\Delta t)", "Im(\\lambda\\Delta t)");
    const auto xl = limits_or(spec.x_limits, {-4.0, 1.5});
    const auto yl = limits_or(spec.y_limits, {-3.5, 3.5});
    p.x.limits = xl, p.y.limits = yl;
    p.x.exact = spec.x_limits.has_value(), p.y.exact = spec.y_limits.has_value();
    p.aspect = 1.0;
    // axes through the origin
    p.series.push_back(
        {{{xl.first, 0}, {xl.second, 0}}, {}, plot::with_alpha(theme.muted, 0.6f), 1.5f, 0, 0, ""});
    p.series.push_back(
        {{{0, yl.first}, {0, yl.second}}, {}, plot::with_alpha(theme.muted, 0.6f), 1.5f, 0, 0, ""});
    for (const auto& sc : in.schemes) {
        plot::Series contour;
        contour.color = scheme_color(sc, theme);
        contour.width = theme.line_width;
        contour.label = scheme_title(sc);
        contour.points = analysis::stability_boundary(*sim::find_scheme(sc), xl, yl, 221, 281);
        p.series.push_back(std::move(contour));
    }
    p.markers.push_back(spring_markers(s, theme));
    p.notes.push_back({"stable where |R(\\lambda\\Delta t)| \\le 1",
                       {0.03, 0.04},
                       false,
                       text::HAlign::left,
                       text::VAlign::top,
                       theme.muted,
                       0});
    return p;
}

}  // namespace phasespace::figure

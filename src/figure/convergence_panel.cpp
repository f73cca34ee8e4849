#include "figure/convergence_panel.h"

#include <cmath>
#include <cstdio>

#include "analysis/convergence.h"
#include "figure/schemes.h"
#include "sim/registry.h"

namespace phasespace::figure {

plot::Panel convergence_panel(const scene::Scene& s, const PanelInstance& in,
                              const plot::Theme& theme) {
    const scene::Panel& spec = in.spec;
    plot::Panel p = titled_panel(in, "time step \\Delta t [s]", "global error at T [m]");
    p.x.log = true;
    p.y.log = spec.log_y;  // scene-format.md: log_y, true unless the panel says false
    p.legend_corner = plot::Corner::bottom_right;
    const double m = s.model.m[0], k = s.model.k[0], c = s.model.c[0];
    const auto states = scene::initial_states(s);
    const analysis::State start{states[0].q, states[0].v};
    for (const auto& sc : in.schemes) {
        const std::vector<analysis::ConvergencePoint> pts = analysis::error_sweep(
            *sim::find_scheme(sc), m, k, c, start, spec.convergence_duration,
            spec.convergence_dt[0], spec.convergence_dt[1], spec.convergence_points);
        plot::Series ser;
        for (const analysis::ConvergencePoint& pt : pts) ser.points.push_back({pt.dt, pt.error});
        ser.color = scheme_color(sc, theme);
        ser.width = theme.line_width;
        char buf[128];
        const double slope = pts.size() >= 2 ? analysis::fit_loglog_slope(pts) : std::nan("");
        std::snprintf(buf, sizeof buf, "%s: slope %.2f", scheme_title(sc).c_str(), slope);
        ser.label = buf;
        plot::Markers mk;
        mk.points = ser.points;
        mk.style = {render::MarkerShape::disc, 8, ser.color, {0, 0, 0, 0}, 0};
        p.series.push_back(std::move(ser));
        p.markers.push_back(std::move(mk));
    }
    return p;
}

}  // namespace phasespace::figure

#include "figure/convergence_panel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "analysis/convergence.h"
#include "figure/schemes.h"
#include "scene/caption.h"
#include "sim/registry.h"

namespace phasespace::figure {
namespace {

/// Relative difference below which two schemes' errors count as the same (coincident lines:
/// schemes whose step matrices agree on the linear spring, e.g. Heun, midpoint and Ralston).
constexpr double kSameError = 1e-6;

/// One drawn line: the schemes whose sweeps coincide, their sweep and its fit.
struct Group {
    std::vector<std::string> schemes;
    std::vector<analysis::ConvergencePoint> points;
    analysis::AsymptoticFit fit;
};

bool same_sweep(const std::vector<analysis::ConvergencePoint>& a,
                const std::vector<analysis::ConvergencePoint>& b) {
    if (a.size() != b.size() || a.empty()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (a[i].dt != b[i].dt) return false;
        if (std::abs(a[i].error - b[i].error) > kSameError * std::max(a[i].error, b[i].error))
            return false;
    }
    return true;
}

/// A reference triangle of slope `order` under the fitted line of `g`: half a decade of dt
/// wide, at the middle of the fitted range, a factor 3 below the line, with the order written
/// by its vertical leg.
void add_slope_triangle(plot::Panel& p, const Group& g, int order, plot::Color color,
                        const plot::Theme& theme) {
    const auto& a = g.points[g.fit.first];
    const auto& b = g.points[g.fit.last];
    const double mid = std::sqrt(a.dt * b.dt);
    const double x0 = mid / std::pow(10.0, 0.25), x1 = mid * std::pow(10.0, 0.25);
    // the fitted line through the fit range's geometric centre
    const double ey = std::sqrt(a.error * b.error);
    const double y_at_x0 = ey * std::pow(x0 / mid, g.fit.slope) / 3;
    const double y1 = y_at_x0 * std::pow(x1 / x0, order);
    plot::Series tri;
    tri.points = {{x0, y_at_x0}, {x1, y_at_x0}, {x1, y1}, {x0, y_at_x0}};
    tri.color = plot::with_alpha(color, 0.85f);
    tri.width = 1.5f;
    p.series.push_back(std::move(tri));
    p.notes.push_back({std::to_string(order),
                       {x1 * 1.06, std::sqrt(y_at_x0 * y1)},
                       true,
                       text::HAlign::left,
                       text::VAlign::middle,
                       theme.muted,
                       0});
}

/// The convergence study's own placeholders in a panel title: {T}, {dt_min}, {dt_max} and
/// {omega_dt_max} (scene-format.md); the scene's were filled before.
std::string study_title(std::string title, const scene::Panel& spec, double omega) {
    const std::pair<const char*, double> fields[] = {
        {"{T}", spec.convergence_duration},
        {"{dt_min}", spec.convergence_dt[0]},
        {"{dt_max}", spec.convergence_dt[1]},
        {"{omega_dt_max}", omega * spec.convergence_dt[1]}};
    for (const auto& [key, value] : fields) {
        const std::string text = scene::caption_number(value);
        const std::size_t len = std::char_traits<char>::length(key);
        for (std::size_t at; (at = title.find(key)) != std::string::npos;)
            title.replace(at, len, text);
    }
    return title;
}

}  // namespace

plot::Panel convergence_panel(const scene::Scene& s, const PanelInstance& in,
                              const plot::Theme& theme) {
    const scene::Panel& spec = in.spec;
    plot::Panel p =
        titled_panel(in, "time step \\Delta t [s]",
                     "error \\sqrt(\\Delta q^2 + (\\Delta\\dot{q}/\\omega)^2) at T [m]");
    p.x.log = true;
    p.y.log = spec.log_y;  // scene-format.md: log_y, true unless the panel says false
    p.legend_corner = plot::Corner::bottom_right;
    const double m = s.model.m[0], k = s.model.k[0], c = s.model.c[0];
    p.title = study_title(p.title, spec, std::sqrt(k / m));
    const auto states = scene::initial_states(s);
    const analysis::State start{states[0].q, states[0].v};
    std::vector<Group> groups;
    for (const auto& sc : in.schemes) {
        std::vector<analysis::ConvergencePoint> pts = analysis::error_sweep(
            *sim::find_scheme(sc), m, k, c, start, spec.convergence_duration,
            spec.convergence_dt[0], spec.convergence_dt[1], spec.convergence_points);
        auto same = std::find_if(groups.begin(), groups.end(),
                                 [&](const Group& g) { return same_sweep(g.points, pts); });
        if (same != groups.end()) {
            same->schemes.push_back(sc);
            continue;
        }
        Group g{{sc}, std::move(pts), {}};
        g.fit = analysis::asymptotic_fit(g.points);
        groups.push_back(std::move(g));
    }
    double lo = std::numeric_limits<double>::infinity(), hi = 0;
    std::vector<int> triangles;  // the orders that have a triangle already
    for (const Group& g : groups) {
        plot::Series ser;
        for (const analysis::ConvergencePoint& pt : g.points) {
            ser.points.push_back({pt.dt, pt.error});
            lo = std::min(lo, pt.error), hi = std::max(hi, pt.error);
        }
        ser.color = scheme_color(g.schemes.front(), theme);
        ser.width = theme.line_width;
        std::string names;
        for (const auto& sc : g.schemes) names += (names.empty() ? "" : " = ") + scheme_title(sc);
        char buf[256];
        const double slope = g.points.size() >= 2 ? g.fit.slope : std::nan("");
        std::snprintf(buf, sizeof buf, "%s: slope %.2f", names.c_str(), slope);
        ser.label = buf;
        plot::Markers mk;
        mk.points = ser.points;
        mk.style = {render::MarkerShape::disc, 8, ser.color, {0, 0, 0, 0}, 0};
        const plot::Color col = ser.color;
        p.series.push_back(std::move(ser));
        p.markers.push_back(std::move(mk));
        const int order = static_cast<int>(std::lround(slope));
        if (g.fit.asymptotic && order >= 1 &&
            std::find(triangles.begin(), triangles.end(), order) == triangles.end()) {
            add_slope_triangle(p, g, order, col, theme);
            triangles.push_back(order);
        }
    }
    // the data's extent (and the triangles'), not padded to whole decades
    for (const plot::Series& ser : p.series)
        for (const auto& pt : ser.points) lo = std::min(lo, pt.y), hi = std::max(hi, pt.y);
    if (hi > 0 && std::isfinite(lo)) {
        p.x.limits = std::pair{spec.convergence_dt[0] / 1.3, spec.convergence_dt[1] * 1.3};
        p.y.limits = std::pair{lo / 2.5, hi * 2.5};
    }
    return p;
}

}  // namespace phasespace::figure

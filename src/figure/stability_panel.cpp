#include "figure/stability_panel.h"

#include <cmath>
#include <string>
#include <vector>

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

// Grid resolutions: the shading's rows and columns, the contour's grid, the label's cells.
constexpr int kFillColumns = 241, kFillRows = 481;
constexpr int kContourX = 331, kContourY = 421;
constexpr int kLabelX = 110, kLabelY = 140;

}  // namespace

plot::Panel stability_panel(const scene::Scene& s, const PanelInstance& in,
                            const plot::Theme& theme) {
    const scene::Panel& spec = in.spec;
    plot::Panel p = titled_panel(in, "Re(\\lambda\\Delta t)", "Im(\\lambda\\Delta t)");
    // wide enough for backward Euler's whole circle |z - 1| = 1
    const auto xl = limits_or(spec.x_limits, {-4.5, 2.5});
    const auto yl = limits_or(spec.y_limits, {-3.5, 3.5});
    p.x.limits = xl, p.y.limits = yl;
    p.x.exact = spec.x_limits.has_value(), p.y.exact = spec.y_limits.has_value();
    p.aspect = 1.0;
    // equal aspect may show more than the limits: shade, trace and draw the axes over a window
    // half as large again on every side (the panel clips them)
    const double wx = 0.5 * (xl.second - xl.first), wy = 0.5 * (yl.second - yl.first);
    const std::pair<double, double> xw{xl.first - wx, xl.second + wx},
        yw{yl.first - wy, yl.second + wy};
    // axes through the origin
    for (const std::vector<glm::dvec2>& axis :
         {std::vector<glm::dvec2>{{xw.first, 0}, {xw.second, 0}},
          std::vector<glm::dvec2>{{0, yw.first}, {0, yw.second}}}) {
        plot::Series line;
        line.points = axis;
        line.color = theme.faint;
        line.width = 1.5f;
        line.guide = true;
        p.series.push_back(std::move(line));
    }
    // only schemes with a stability function R(z); coincident ones (same step on the linear
    // model) are drawn once with one legend entry
    std::vector<sim::SchemePtr> kept;
    std::vector<std::string> kept_names, dropped;
    for (const auto& sc : in.schemes) {
        sim::SchemePtr scheme = sim::find_scheme(sc);
        if (analysis::has_stability_function(*scheme)) {
            kept.push_back(std::move(scheme));
            kept_names.push_back(sc);
        } else {
            dropped.push_back(scheme_title(sc));
        }
    }
    std::vector<const sim::Scheme*> raw;
    for (const auto& k : kept) raw.push_back(k.get());
    const auto groups = analysis::coincident_groups(raw);
    // one region: a clear tint; overlapping regions: lighter, so that they add up
    const float fill_alpha = groups.size() > 1 ? 0.16f : 0.26f;
    for (const auto& group : groups) {
        const sim::Scheme& scheme = *kept[group.front()];
        const std::string& first = kept_names[group.front()];
        const plot::Color color = scheme_color(first, theme);
        for (auto& poly : analysis::stable_polygons(scheme, xw, yw, kFillColumns, kFillRows))
            p.fills.push_back({std::move(poly), plot::with_alpha(color, fill_alpha), {}});
        plot::Series contour;
        contour.color = color;
        contour.width = theme.line_width;
        for (std::size_t i : group) {
            if (!contour.label.empty()) contour.label += " = ";
            contour.label += scheme_title(kept_names[i]);
        }
        contour.points = analysis::stability_boundary(scheme, xw, yw, kContourX, kContourY);
        p.series.push_back(std::move(contour));
        if (const auto at = analysis::stable_label_point(scheme, xl, yl, kLabelX, kLabelY)) {
            p.notes.push_back(
                {"stable", *at, true, text::HAlign::center, text::VAlign::middle, theme.text, 0});
        }
    }
    p.markers.push_back(spring_markers(s, theme));
    // what the shading means is written inside each region ("stable"); the note names only
    // the schemes that have no region
    if (!dropped.empty()) {
        std::string note = "not drawn (partitioned, no R(z)): ";
        for (std::size_t i = 0; i < dropped.size(); ++i) {
            if (i > 0) note += ", ";
            note += dropped[i];
        }
        p.notes.push_back(
            {note, {0.03, 0.04}, false, text::HAlign::left, text::VAlign::top, theme.muted, 0});
    }
    return p;
}

}  // namespace phasespace::figure

#include "figure/sweep_panel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "analysis/stability.h"
#include "analysis/step_matrix.h"
#include "figure/schemes.h"
#include "sim/registry.h"

namespace phasespace::figure {
namespace {

constexpr int kSweepPoints = 301;

/// The panel's schemes grouped by identical linear steps: one curve and legend entry each.
struct Group {
    std::vector<std::string> names;
    sim::SchemePtr scheme;  ///< the first member
    std::string title;      ///< "Heun = Midpoint = Ralston"
    plot::Color color;
};

std::vector<Group> groups_of(const std::vector<std::string>& names, const plot::Theme& theme) {
    std::vector<sim::SchemePtr> schemes;
    std::vector<const sim::Scheme*> raw;
    for (const auto& n : names) {
        schemes.push_back(sim::find_scheme(n));
        raw.push_back(schemes.back().get());
    }
    std::vector<Group> out;
    for (const auto& g : analysis::coincident_groups(raw)) {
        Group grp;
        grp.scheme = schemes[g.front()];
        grp.color = scheme_color(names[g.front()], theme);
        for (std::size_t i : g) {
            grp.names.push_back(names[i]);
            if (!grp.title.empty()) grp.title += " = ";
            grp.title += scheme_title(names[i]);
        }
        out.push_back(std::move(grp));
    }
    return out;
}

double omega_dt_at(const scene::Panel& spec, int i, int n) {
    return spec.omega_dt[0] + (spec.omega_dt[1] - spec.omega_dt[0]) * i / (n - 1);
}

/// "stable for omega dt < 2.828", "unstable at every omega dt", "stable at every omega dt".
std::string limit_text(const std::optional<double>& limit, double range_end) {
    char buf[96];
    if (!limit) {
        std::snprintf(buf, sizeof buf, "always stable (to %.3g)", range_end);
    } else if (*limit == 0) {
        std::snprintf(buf, sizeof buf, "never stable");
    } else {
        std::snprintf(buf, sizeof buf, "stable for \\omega\\Delta t < %.4g", *limit);
    }
    return buf;
}

}  // namespace

plot::Panel sweep_panel(const PanelInstance& in, const plot::Theme& theme, bool period) {
    const scene::Panel& spec = in.spec;
    plot::Panel p = titled_panel(
        in, "\\omega\\Delta t",
        period ? "period error T_{num} / T_{exact} - 1" : "spectral radius of M (growth per step)");
    p.x.limits = {spec.omega_dt[0], spec.omega_dt[1]};
    p.y.limits = limits_or(spec.y_limits, period ? std::pair{-0.5, 1.0} : std::pair{0.0, 2.5});
    if (spec.x_limits) p.x.limits = limits_or(spec.x_limits, {0, 3});
    const double level = period ? 0.0 : 1.0;
    p.series.push_back({{{spec.omega_dt[0], level}, {spec.omega_dt[1], level}},
                        {},
                        plot::with_alpha(theme.muted, 0.8f),
                        1.5f,
                        8,
                        6,
                        ""});
    const double search_to = std::max(4.0, spec.omega_dt[1]);
    // curves of different schemes that coincide (symplectic Euler, its twin and Verlet; forward
    // and backward Euler's period error) share a legend entry when their limits agree too, and
    // are drawn dashed over the first otherwise, so that neither hides the other
    struct Entry {
        std::size_t series;
        std::string titles, limit;
    };
    std::vector<Entry> entries;
    auto same_curve = [](const plot::Series& a, const plot::Series& b) {
        for (std::size_t i = 0; i < a.points.size(); ++i) {
            const double u = a.points[i].y, v = b.points[i].y;
            if (std::isnan(u) != std::isnan(v)) return false;
            if (!std::isnan(u) && std::abs(u - v) > 1e-9 * std::max(1.0, std::abs(u))) return false;
        }
        return true;
    };
    for (const Group& g : groups_of(in.schemes, theme)) {
        plot::Series ser;
        ser.color = g.color;
        ser.width = theme.line_width;
        for (int i = 0; i < kSweepPoints; ++i) {
            const double x = omega_dt_at(spec, i, kSweepPoints);
            if (x <= 0) {
                ser.points.push_back({x, period ? 0.0 : 1.0});
                continue;
            }
            const analysis::StepAnalysis a = analysis::analyse_step(*g.scheme, x, 1, 1, 0);
            const double y = period ? a.period_error.value_or(std::nan("")) : a.spectral_radius;
            ser.points.push_back({x, y});
        }
        const std::optional<double> limit = analysis::stability_limit(*g.scheme, search_to);
        const std::string limit_label = limit_text(limit, search_to);
        if (limit && *limit > 0 && *limit <= spec.omega_dt[1]) {
            const analysis::StepAnalysis at = analysis::analyse_step(*g.scheme, *limit, 1, 1, 0);
            const double y = period ? at.period_error.value_or(std::nan("")) : 1.0;
            if (std::isfinite(y)) {
                plot::Markers mk;
                mk.points.push_back({*limit, y});
                mk.style = {render::MarkerShape::diamond, 16, g.color, theme.text, 1.5f};
                p.markers.push_back(std::move(mk));
            }
        }
        bool merged = false, dashed = false;
        for (Entry& e : entries) {
            if (!same_curve(p.series[e.series], ser)) continue;
            if (e.limit == limit_label) {
                e.titles += " = ";
                e.titles += g.title;
                merged = true;
            } else {
                dashed = true;
            }
            break;
        }
        if (merged) continue;
        if (dashed) ser.dash = 12, ser.gap = 10;
        entries.push_back({p.series.size(), g.title, limit_label});
        p.series.push_back(std::move(ser));
    }
    for (const Entry& e : entries) p.series[e.series].label = e.titles + ": " + e.limit;
    p.notes.push_back({period ? "n/a (gap): the step's eigenvalues are real and positive"
                              : "diamonds: each scheme's stability limit (computed)",
                       {0.03, 0.04},
                       false,
                       text::HAlign::left,
                       text::VAlign::top,
                       theme.muted,
                       0});
    p.legend_corner = period ? plot::Corner::bottom_left : plot::Corner::top_right;
    return p;
}

plot::Panel eigenvalue_panel(const PanelInstance& in, const plot::Theme& theme) {
    const scene::Panel& spec = in.spec;
    plot::Panel p = titled_panel(in, "Re \\lambda", "Im \\lambda");
    p.x.limits = limits_or(spec.x_limits, {-2.2, 2.2});
    p.y.limits = limits_or(spec.y_limits, {-1.6, 1.6});
    p.aspect = 1.0;
    // the unit circle
    plot::Series circle;
    for (int i = 0; i <= 360; ++i) {
        const double t = 2 * std::numbers::pi * i / 360;
        circle.points.push_back({std::cos(t), std::sin(t)});
    }
    circle.color = plot::with_alpha(theme.muted, 0.9f);
    circle.width = 1.5f;
    circle.dash = 8, circle.gap = 6;
    circle.label = "|\\lambda| = 1";
    constexpr int kPoints = 501;
    std::string collisions;
    for (const Group& g : groups_of(in.schemes, theme)) {
        plot::Series upper, lower;
        upper.color = lower.color = g.color;
        upper.width = lower.width = theme.line_width;
        upper.label = g.title;
        for (int i = 0; i < kPoints; ++i) {
            const double x = omega_dt_at(spec, i, kPoints);
            const auto ev = analysis::eigenvalues(*g.scheme, x);
            // the branch with Im >= 0 (or the larger real one) first
            const bool swap = ev[0].imag() < ev[1].imag() ||
                              (ev[0].imag() == ev[1].imag() && ev[0].real() < ev[1].real());
            const auto a = swap ? ev[1] : ev[0], b = swap ? ev[0] : ev[1];
            upper.points.push_back({a.real(), a.imag()});
            lower.points.push_back({b.real(), b.imag()});
        }
        plot::Markers end;
        end.points = {upper.points.back(), lower.points.back()};
        end.style = {render::MarkerShape::disc, 10, g.color, theme.text, 1.0f};
        p.markers.push_back(std::move(end));
        // a collision on the unit circle: where an area-preserving step leaves it
        const std::optional<double> limit = analysis::stability_limit(*g.scheme, 4.0);
        if (limit && *limit > 0 && *limit <= spec.omega_dt[1]) {
            const auto ev = analysis::eigenvalues(*g.scheme, *limit);
            const double gap = std::abs(ev[0] - ev[1]);
            if (std::abs(std::abs(ev[0]) - 1) < 1e-6 && gap < 1e-3) {
                plot::Markers mk;
                mk.points.push_back({ev[0].real(), 0});
                mk.style = {render::MarkerShape::cross, 22, g.color, g.color, 3};
                p.markers.push_back(std::move(mk));
                char buf[160];
                std::snprintf(
                    buf, sizeof buf, "%s%s: double \\lambda = %+.0f at \\omega\\Delta t = %.4f",
                    collisions.empty() ? "" : "; ", g.title.c_str(), ev[0].real(), *limit);
                collisions += buf;
            }
        }
        p.series.push_back(std::move(upper));
        p.series.push_back(std::move(lower));
    }
    p.series.push_back(std::move(circle));  // last: visible over the tracks that run on it
    char range[96];
    std::snprintf(range, sizeof range, "\\omega\\Delta t from %.3g to %.3g; dots: the end",
                  spec.omega_dt[0], spec.omega_dt[1]);
    p.notes.push_back(
        {range, {0.03, 0.04}, false, text::HAlign::left, text::VAlign::top, theme.muted, 0});
    if (!collisions.empty()) {
        p.notes.push_back({"crosses: " + collisions,
                           {0.03, 0.96},
                           false,
                           text::HAlign::left,
                           text::VAlign::bottom,
                           theme.text,
                           0});
    }
    return p;
}

}  // namespace phasespace::figure

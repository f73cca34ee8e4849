#include "figure/portrait.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "analysis/phase_portrait.h"
#include "figure/panel.h"

namespace phasespace::figure {
namespace {

using glm::dvec2;
using scene::Overlay;

/// The panel's window; with equal aspect (which may widen an axis) twice as large about its
/// centre, so that a widened panel is still covered.
analysis::PhaseWindow portrait_window(const plot::Panel& p) {
    analysis::PhaseWindow w{p.x.limits->first, p.x.limits->second, p.y.limits->first,
                            p.y.limits->second};
    if (p.aspect && !(p.x.exact && p.y.exact)) {
        const double cq = 0.5 * (w.q0 + w.q1), hq = w.q1 - w.q0;
        const double cv = 0.5 * (w.v0 + w.v1), hv = w.v1 - w.v0;
        w = {cq - hq, cq + hq, cv - hv, cv + hv};
    }
    return w;
}

/// A curve (points broken by NaN) as one series.
plot::Series curve(std::vector<dvec2> points, plot::Color color, float width, float dash, float gap,
                   std::string label) {
    plot::Series s;
    // the portrait's curves are references under the orbits, not data: a legend may cover them
    s.guide = true;
    s.points = std::move(points);
    s.color = color;
    s.width = width;
    s.dash = dash, s.gap = gap;
    s.label = std::move(label);
    return s;
}

/// The index of parameter `name` in the law's columns, or -1.
int param_index(const sim::Ensemble& e, const char* name) {
    if (!e.force) return -1;
    const auto& ps = e.force->params();
    for (std::size_t j = 0; j < ps.size(); ++j)
        if (ps[j].name == name) return static_cast<int>(j);
    return -1;
}

/// How an equilibrium class is marked.
render::MarkerStyle equilibrium_style(analysis::EquilibriumKind kind, const plot::Theme& theme) {
    using K = analysis::EquilibriumKind;
    using render::MarkerShape;
    const plot::Color ink = theme.text;
    const plot::Color hollow = theme.panel.a > 0 ? theme.panel : theme.background;
    switch (kind) {
        case K::centre:
            return {MarkerShape::plus, 16, ink, {0, 0, 0, 0}, 0};
        case K::saddle:
            return {MarkerShape::cross, 16, ink, {0, 0, 0, 0}, 0};
        case K::stable_focus:
            return {MarkerShape::disc, 13, ink, ink, 0};
        case K::unstable_focus:
            return {MarkerShape::diamond, 16, hollow, ink, 2.5f};
        case K::stable_node:
            return {MarkerShape::square, 12, ink, ink, 0};
        case K::unstable_node:
            return {MarkerShape::square, 12, hollow, ink, 2.5f};
        case K::degenerate:
            break;
    }
    return {MarkerShape::diamond, 14, ink, ink, 0};
}

void add_equilibria(plot::Panel& p, const sim::Ensemble& start, const plot::Theme& theme) {
    const auto [q0, q1] = *p.x.limits;
    const auto [v0, v1] = *p.y.limits;
    if (!(v0 <= 0 && v1 >= 0)) return;  // rest points lie on v = 0
    const std::vector<analysis::Equilibrium> eq = analysis::equilibria(start, 0, q0, q1);
    for (int kind = 0; kind <= static_cast<int>(analysis::EquilibriumKind::degenerate); ++kind) {
        const auto k = static_cast<analysis::EquilibriumKind>(kind);
        plot::Markers mk;
        for (const analysis::Equilibrium& e : eq)
            if (e.kind == k) mk.points.push_back({e.q, 0});
        if (mk.points.empty()) continue;
        mk.style = equilibrium_style(k, theme);
        mk.label = std::string(analysis::equilibrium_name(k));
        p.markers.push_back(std::move(mk));
    }
}

void add_streamlines(plot::Panel& p, const analysis::SpringLaw& law, const analysis::PhaseWindow& w,
                     bool widened, const plot::Theme& theme, double t) {
    analysis::StreamlineParams prm;
    if (widened) prm.separation *= 0.5, prm.step *= 0.5;
    const plot::Color col = theme.faint;
    std::vector<dvec2> all;
    const double sq = w.q1 - w.q0, sv = w.v1 - w.v0;
    for (const auto& line : analysis::streamlines(law, t, w, prm)) {
        if (!all.empty()) all.push_back({std::nan(""), std::nan("")});
        all.insert(all.end(), line.begin(), line.end());
        // an arrow head at the middle of each line long enough for one
        if (line.size() < 24) continue;
        const std::size_t mid = line.size() / 2;
        const dvec2 a = line[mid - 1], b = line[mid];
        const double len = std::hypot((b.x - a.x) / sq, (b.y - a.y) / sv);
        if (len > 0) p.arrows.push_back({a, a + (b - a) * (0.012 / len), col, 1.2f, 9});
    }
    p.series.push_back(curve(std::move(all), col, 1.2f, 0, 0, "streamlines"));
}

}  // namespace

bool field_moves_with_t(const scene::Panel& spec, const sim::Ensemble& start) {
    const bool field = has(spec, Overlay::flow_field) || has(spec, Overlay::streamlines) ||
                       has(spec, Overlay::nullclines);
    return field && start.force && start.force->depends_on_t();
}

double underlay_time(const scene::Panel& spec, const sim::Ensemble& start,
                     const scene::Animation* animation, double frame_t) {
    return animation != nullptr && field_moves_with_t(spec, start) ? frame_t : 0;
}

void add_general_flow_field(plot::Panel& p, const sim::Ensemble& start, const plot::Theme& theme,
                            double t) {
    const auto [q0, q1] = *p.x.limits;
    const auto [v0, v1] = *p.y.limits;
    const analysis::SpringLaw law(start, 0);
    const int g = 13;
    double vmax = 0;
    std::vector<std::pair<dvec2, dvec2>> at;
    for (int i = 0; i < g; ++i)
        for (int j = 0; j < g; ++j) {
            const double q = q0 + (q1 - q0) * (i + 0.5) / g, v = v0 + (v1 - v0) * (j + 0.5) / g;
            const dvec2 r = law.rate(t, q, v);
            if (!std::isfinite(r.x) || !std::isfinite(r.y)) continue;
            at.push_back({{q, v}, r});
            vmax = std::max(vmax, std::hypot(r.x / (q1 - q0), r.y / (v1 - v0)));
        }
    if (!(vmax > 0)) return;
    const double len = 0.6 / g / vmax;  // in window fractions
    for (const auto& [x, r] : at) p.arrows.push_back({x, x + r * len, theme.faint, 1.5f, 8});
}

void add_portrait_underlays(plot::Panel& p, const scene::Panel& spec, const sim::Ensemble& start,
                            const plot::Theme& theme, double t) {
    const analysis::PhaseWindow w = portrait_window(p);
    const bool widened = w.q1 - w.q0 > p.x.limits->second - p.x.limits->first;
    const int nx = widened ? 241 : 161, ny = widened ? 181 : 121;
    const analysis::SpringLaw law(start, 0);
    if (has(spec, Overlay::levels)) {
        std::vector<dvec2> all;
        for (double level : analysis::energy_levels(law, w, 8)) {
            std::vector<dvec2> pts = analysis::energy_level_set(law, w, level, nx, ny);
            if (!all.empty() && !pts.empty()) all.push_back({std::nan(""), std::nan("")});
            all.insert(all.end(), pts.begin(), pts.end());
        }
        p.series.push_back(curve(std::move(all), theme.faint, 1.2f, 0, 0, "energy levels"));
    }
    if (has(spec, Overlay::separatrices)) {
        std::vector<dvec2> all;
        for (const analysis::Separatrix& s : analysis::separatrices(start, 0, w, nx, ny)) {
            if (!all.empty() && !s.points.empty()) all.push_back({std::nan(""), std::nan("")});
            all.insert(all.end(), s.points.begin(), s.points.end());
        }
        if (!all.empty())
            p.series.push_back(curve(std::move(all), theme.text, 2, 9, 5, "separatrix"));
    }
    if (has(spec, Overlay::streamlines)) add_streamlines(p, law, w, widened, theme, t);
    if (has(spec, Overlay::nullclines)) {
        analysis::Nullclines n = analysis::nullclines(law, t, w, nx, ny);
        n.v_zero = {{w.q0 - (w.q1 - w.q0), 0}, {w.q1 + (w.q1 - w.q0), 0}};
        p.series.push_back(curve(std::move(n.v_zero), plot::with_alpha(theme.muted, 0.9f), 1.6f, 3,
                                 4, "nullcline \\dot{q} = 0"));
        p.series.push_back(curve(std::move(n.f_zero), plot::with_alpha(theme.muted, 0.9f), 1.6f, 12,
                                 4, "nullcline \\dot{v} = 0"));
    }
}

void add_portrait_overlays(plot::Panel& p, const scene::Panel& spec, const sim::Ensemble& start,
                           double duration, const plot::Theme& theme) {
    const std::size_t springs = std::min(start.size(), kMaxExactOrbits);
    if (has(spec, Overlay::reference) && duration > 0) {
        const analysis::PhaseWindow w{p.x.limits->first, p.x.limits->second, p.y.limits->first,
                                      p.y.limits->second};
        analysis::ReferenceParams prm;
        prm.dt_start = std::min(0.01, duration / 2000);
        for (std::size_t i = 0; i < springs; ++i) {
            const analysis::Reference r =
                analysis::reference_solution(start, i, start.q[i], start.v[i], duration, w, prm);
            plot::Series ref = curve(r.orbit, theme.text, 2, 10, 8, i == 0 ? "reference" : "");
            ref.guide = false;  // an orbit: data the legend should not hide
            p.series.insert(p.series.begin(), std::move(ref));
            if (!r.converged && i == 0) {
                char buf[160];
                std::snprintf(buf, sizeof buf,
                              "reference not converged: halving \u0394t = %.3g moves it %.3g of "
                              "the window",
                              r.dt, r.deviation);
                p.notes.push_back({buf,
                                   {0.03, 0.04},
                                   false,
                                   text::HAlign::left,
                                   text::VAlign::top,
                                   theme.text,
                                   0});
            }
        }
    }
    if (has(spec, Overlay::poincare)) {
        const int omega = param_index(start, "Omega");
        for (std::size_t i = 0; omega >= 0 && i < springs; ++i) {
            const double om = start.p[static_cast<std::size_t>(omega)][i];
            if (!(om > 0)) continue;
            const auto periods =
                static_cast<std::size_t>(std::floor(duration * om / (2 * std::numbers::pi))) + 1;
            plot::Markers mk;
            mk.points = analysis::poincare_section(start, i, start.q[i], start.v[i], om, 0,
                                                   std::min<std::size_t>(periods, 20000));
            mk.style = {render::MarkerShape::disc, 9, theme.text, {0, 0, 0, 0}, 0};
            if (i == 0) mk.label = "Poincar\u00e9 section, t = 2\\pi n / \\Omega";
            p.markers.push_back(std::move(mk));
        }
    }
    if (has(spec, Overlay::equilibria)) add_equilibria(p, start, theme);
}

void wrap_panel_angles(plot::Panel& p) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (plot::Series& s : p.series) {
        std::vector<dvec2> pts;
        std::vector<plot::Color> cols;
        pts.reserve(s.points.size());
        for (std::size_t j = 0; j < s.points.size(); ++j) {
            const dvec2 raw = s.points[j];
            const dvec2 w{std::isfinite(raw.x) ? analysis::wrap_angle(raw.x) : raw.x, raw.y};
            if (!pts.empty() && std::isfinite(w.x) && std::isfinite(pts.back().x) &&
                std::fabs(w.x - pts.back().x) > std::numbers::pi) {
                pts.push_back({nan, nan});
                if (!s.colors.empty()) cols.push_back(s.colors[j]);
            }
            pts.push_back(w);
            if (!s.colors.empty()) cols.push_back(s.colors[j]);
        }
        s.points = std::move(pts);
        if (!s.colors.empty()) s.colors = std::move(cols);
    }
    for (plot::Markers& m : p.markers)
        for (dvec2& q : m.points)
            if (std::isfinite(q.x)) q.x = analysis::wrap_angle(q.x);
    for (plot::Arrow& a : p.arrows) {
        if (!std::isfinite(a.from.x) || !std::isfinite(a.to.x)) continue;
        const double shift = analysis::wrap_angle(a.from.x) - a.from.x;
        a.from.x += shift, a.to.x += shift;
    }
}

}  // namespace phasespace::figure

#include "figure/scene_figure.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "analysis/convergence.h"
#include "analysis/energy.h"
#include "analysis/exact.h"
#include "analysis/step_matrix.h"
#include "core/error.h"
#include "core/format.h"
#include "plot/theme.h"
#include "sim/registry.h"

namespace phasespace::figure {
namespace {

using glm::dvec2;
using scene::Overlay;
using scene::PanelKind;

/// The samples of a run with the indices of the whole run, whether its trajectory holds every
/// sample or a window of them (sim::BatchRun::first_kept); reading a sample that is not held
/// throws, so a frame can never be drawn from missing data.
class Samples {
  public:
    explicit Samples(const sim::BatchRun& r)
        : t_(r.trajectory),
          base_(r.first_kept),
          samples_(r.first_kept > 0 ? r.first_kept + r.trajectory.samples() - 1
                                    : r.trajectory.samples()),
          last_step_(r.first_kept > 0 ? r.last_step : 0),
          dropped_max_(r.first_kept > 0 ? &r.dropped_max_abs_q : nullptr) {}

    std::size_t samples() const { return samples_; }
    double dt() const { return t_.dt(); }
    std::int64_t every() const { return t_.every(); }
    std::int64_t step(std::size_t s) const {
        if (base_ == 0) return t_.step(s);
        return s + 1 == samples_ ? last_step_ : static_cast<std::int64_t>(s) * t_.every();
    }
    double t(std::size_t s) const { return static_cast<double>(step(s)) * t_.dt(); }
    double q(std::size_t spring, std::size_t s) const { return t_.q(spring, row(s)); }
    double v(std::size_t spring, std::size_t s) const { return t_.v(spring, row(s)); }
    /// Whether sample s is held.
    bool held(std::size_t s) const { return base_ == 0 || s == 0 || s >= base_; }
    /// The largest finite |q| of a spring over every sample, held or not.
    double max_abs_q(std::size_t spring) const {
        double m = dropped_max_ != nullptr ? (*dropped_max_)[spring] : 0;
        for (std::size_t s = 0; s < samples_; ++s) {
            if (!held(s)) s = base_;
            const double x = q(spring, s);
            if (std::isfinite(x)) m = std::max(m, std::abs(x));
        }
        return m;
    }

  private:
    std::size_t row(std::size_t s) const {
        if (base_ == 0 || s == 0) return s;
        if (s < base_) throw Error("animation: sample " + std::to_string(s) + " was dropped");
        return s - base_ + 1;
    }

    const sim::Trajectory& t_;
    std::size_t base_, samples_;
    std::int64_t last_step_;
    const std::vector<double>* dropped_max_;
};

constexpr std::size_t kMaxExactOrbits = 8;
constexpr std::size_t kMaxCurrentMarkers = 256;  ///< animation: current-state markers per run
constexpr std::int64_t kFramesPerPiece = 4;      ///< animation: frames per piece of an orbit

/// The sample where piece m of a growing orbit starts (see plot::Series::chunk): the last
/// multiple of sim.every at or before the step frame m * kFramesPerPiece shows.
std::size_t piece_start(const scene::Animation& a, const Samples& t, std::int64_t m) {
    const double time = static_cast<double>(m * kFramesPerPiece) / a.fps * a.time_scale;
    return static_cast<std::size_t>(std::llround(time / t.dt()) / t.every());
}

/// The pieces of a trajectory that no later frame changes: those ending at or before its last
/// sample at a multiple of sim.every.
int finished_pieces(const scene::Animation& a, const Samples& t) {
    const auto last = static_cast<std::size_t>(t.step(t.samples() - 1) / t.every());
    int m = 0;
    while (piece_start(a, t, m + 1) <= last && piece_start(a, t, m + 1) > piece_start(a, t, m)) ++m;
    return m;
}

/// Whether a run's curves grow in pieces (plot::Series::chunk) in an animation: no trail, and
/// pieces of at least two samples, so that they start at distinct samples.
bool grows_in_pieces(const scene::Animation* a, const Samples& t) {
    return a != nullptr && !(a->trail && *a->trail > 0) &&
           static_cast<double>(kFramesPerPiece) / a->fps * a->time_scale >=
               2 * t.dt() * static_cast<double>(t.every());
}

/// Whether a time panel's curves grow in pieces: nothing under them may change from frame to
/// frame (fixed limits, no exact curve over the run so far).
bool time_panel_grows(const scene::Panel& spec, const scene::Animation* a, const Samples& t) {
    return grows_in_pieces(a, t) && spec.x_limits && spec.y_limits &&
           std::find(spec.overlays.begin(), spec.overlays.end(), Overlay::exact) ==
               spec.overlays.end();
}

std::string dt_text(double dt) { return format_number(dt); }

bool has(const scene::Panel& p, Overlay o) {
    return std::find(p.overlays.begin(), p.overlays.end(), o) != p.overlays.end();
}

std::string expand(std::string title, const std::string& scheme, const std::string& dt) {
    auto replace = [&](const std::string& key, const std::string& value) {
        for (std::size_t at; (at = title.find(key)) != std::string::npos;) {
            title.replace(at, key.size(), value);
        }
    };
    replace("{scheme}", scheme);
    replace("{dt}", dt);
    return title;
}

const sim::BatchRun* find_run(const std::vector<sim::BatchRun>& runs, const std::string& scheme,
                              double dt) {
    for (const sim::BatchRun& r : runs) {
        if (r.spec.scheme->info().name == scheme && r.spec.dt == dt) return &r;
    }
    return nullptr;
}

std::string title_of(const std::string& scheme) {
    try {
        return sim::find_scheme(scheme)->info().title;
    } catch (const std::exception&) {
        return scheme;
    }
}

/// One panel to draw: a scene panel with its scheme and dt subsets fixed.
struct Instance {
    scene::Panel spec;
    std::vector<std::string> schemes;
    std::vector<double> dts;
    std::string title;
};

std::vector<Instance> expand_panels(const scene::Scene& s) {
    std::vector<scene::Panel> specs = s.panels;
    if (specs.empty()) {
        scene::Panel p;
        p.repeat = scene::Repeat::scheme;
        p.title = "{scheme}";
        p.overlays = {Overlay::exact, Overlay::start_end};
        specs.push_back(p);
    }
    std::vector<Instance> out;
    for (const scene::Panel& p : specs) {
        const std::vector<std::string> schemes = p.schemes.empty() ? s.sim.schemes : p.schemes;
        const std::vector<double> dts = p.dt.empty() ? s.sim.dt : p.dt;
        switch (p.repeat) {
            case scene::Repeat::none:
                out.push_back(
                    {p, schemes, dts, expand(p.title, "", dts.size() == 1 ? dt_text(dts[0]) : "")});
                break;
            case scene::Repeat::scheme:
                for (const auto& sc : schemes)
                    out.push_back(
                        {p,
                         {sc},
                         dts,
                         expand(p.title, title_of(sc), dts.size() == 1 ? dt_text(dts[0]) : "")});
                break;
            case scene::Repeat::dt:
                for (double dt : dts)
                    out.push_back({p, schemes, {dt}, expand(p.title, "", dt_text(dt))});
                break;
            case scene::Repeat::scheme_dt:
                for (const auto& sc : schemes)
                    for (double dt : dts)
                        out.push_back({p, {sc}, {dt}, expand(p.title, title_of(sc), dt_text(dt))});
                break;
        }
    }
    return out;
}

/// Samples of the exact orbit from (q0, v0) over [0, duration] (one period when undamped).
std::vector<dvec2> exact_orbit(double m, double k, double c, dvec2 start, double duration) {
    const double w = std::sqrt(k / m);
    const double span = c == 0 ? std::min(duration, 2 * std::numbers::pi / w) : duration;
    const int n = 720;
    std::vector<dvec2> pts;
    for (int i = 0; i <= n; ++i) {
        const auto y = analysis::exact_state(m, k, c, {start.x, start.y}, span * i / n);
        pts.push_back({y.q, y.v});
    }
    return pts;
}

/// Level set of symplectic Euler's modified energy through `start`.
std::vector<dvec2> modified_ellipse(double m, double k, double dt, dvec2 start, bool q_first) {
    auto energy = [&](double q, double v) {
        return q_first ? analysis::symplectic_euler_q_modified_energy(m, k, dt, q, v)
                       : analysis::symplectic_euler_modified_energy(m, k, dt, q, v);
    };
    const double e0 = energy(start.x, start.y);
    const double w = std::sqrt(k / m);
    std::vector<dvec2> pts;
    for (int i = 0; i <= 720; ++i) {
        const double a = 2 * std::numbers::pi * i / 720;
        const double dq = std::cos(a), dv = w * std::sin(a);
        const double e1 = energy(dq, dv);  // quadratic form: energy(r u) = r^2 energy(u)
        const double r = e1 > 0 && e0 > 0 ? std::sqrt(e0 / e1) : 0;
        pts.push_back({r * dq, r * dv});
    }
    return pts;
}

/// The earliest step at which any spring of the run became non-finite (-1: none).
std::int64_t first_nonfinite(const sim::RunResult& r) {
    std::int64_t first = -1;
    for (std::int64_t st : r.nonfinite_step) {
        if (st >= 0 && (first < 0 || st < first)) first = st;
    }
    return first;
}

/// `c` at opacity `alpha` over the panel background, as an opaque colour.
plot::Color blend_over(plot::Color c, float alpha, const plot::Theme& theme) {
    const plot::Color under = theme.panel.a > 0        ? theme.panel
                              : theme.background.a > 0 ? theme.background
                                                       : plot::Color{1, 1, 1, 1};
    return {under.r + (c.r - under.r) * alpha, under.g + (c.g - under.g) * alpha,
            under.b + (c.b - under.b) * alpha, 1.0f};
}

struct Limits {
    std::pair<double, double> q, v;
};

/// A window around the exact orbits of the runs' springs, so a diverging run cannot squash
/// the rest; what leaves it is clipped and noted.
Limits phase_window(const sim::Ensemble& e) {
    double qa = 0, va = 0;
    for (std::size_t i = 0; i < e.size(); ++i) {
        const auto [aq, av] = exact_amplitudes(e.m[i], e.k[i], e.q[i], e.v[i]);
        qa = std::max(qa, aq), va = std::max(va, av);
    }
    if (qa == 0) qa = 1;
    if (va == 0) va = 1;
    const double f = 1.45;
    return {{-f * qa, f * qa}, {-f * va, f * va}};
}

plot::Panel phase_panel(const Instance& in, const std::vector<sim::BatchRun>& runs,
                        const plot::Theme& theme, const scene::Animation* animation,
                        int* finished) {
    const scene::Panel& spec = in.spec;
    plot::Panel p;
    std::vector<plot::Series> pieces;  ///< the growing orbits' pieces, drawn after the rest
    p.title = in.title;
    p.x.label = spec.x_label.empty() ? "position q [m]" : spec.x_label;
    p.y.label = spec.y_label.empty() ? "velocity \\dot{q} [m/s]" : spec.y_label;
    p.legend = spec.legend;
    const sim::BatchRun* first = nullptr;
    for (const auto& sc : in.schemes)
        for (double dt : in.dts)
            if (!first) first = find_run(runs, sc, dt);
    if (!first) return p;
    // the initial states are the trajectory's first sample
    const Samples t0(*first);
    sim::Ensemble start = first->final_state;
    for (std::size_t i = 0; i < start.size(); ++i) start.q[i] = t0.q(i, 0), start.v[i] = t0.v(i, 0);
    const Limits win = phase_window(start);
    p.x.limits = spec.x_limits ? std::optional(std::pair{(*spec.x_limits)[0], (*spec.x_limits)[1]})
                               : std::optional(win.q);
    p.y.limits = spec.y_limits ? std::optional(std::pair{(*spec.y_limits)[0], (*spec.y_limits)[1]})
                               : std::optional(win.v);
    if (spec.equal_aspect) p.aspect = std::sqrt(start.k[0] / start.m[0]);
    const std::size_t n = start.size();
    const double duration = static_cast<double>(t0.step(t0.samples() - 1)) * t0.dt();

    if (has(spec, Overlay::flow_field)) {
        const auto [q0, q1] = *p.x.limits;
        const auto [v0, v1] = *p.y.limits;
        const double m = start.m[0], k = start.k[0], c = start.c[0];
        const int g = 13;
        double vmax = 0;
        for (int i = 0; i < g; ++i)
            for (int j = 0; j < g; ++j) {
                const double q = q0 + (q1 - q0) * (i + 0.5) / g, v = v0 + (v1 - v0) * (j + 0.5) / g;
                vmax =
                    std::max(vmax, std::hypot(v / (q1 - q0), (-(k * q + c * v) / m) / (v1 - v0)));
            }
        for (int i = 0; i < g; ++i)
            for (int j = 0; j < g; ++j) {
                const double q = q0 + (q1 - q0) * (i + 0.5) / g, v = v0 + (v1 - v0) * (j + 0.5) / g;
                const double dq = v, dv = -(k * q + c * v) / m;
                const double len = 0.6 / g / vmax;  // in window fractions
                p.arrows.push_back({{q, v},
                                    {q + dq * len, v + dv * len},
                                    plot::with_alpha(theme.muted, 0.35f),
                                    1.5f,
                                    8});
            }
    }
    bool exact_labelled = false, ellipse_labelled = false;
    const bool many = n > 1;
    for (const auto& sc : in.schemes) {
        for (double dt : in.dts) {
            const sim::BatchRun* run = find_run(runs, sc, dt);
            if (!run) continue;
            const Samples t(*run);
            const plot::Color col = plot::scheme_color(sc);
            const std::string label =
                title_of(sc) + (in.dts.size() > 1 ? ", \\Delta t = " + dt_text(dt) : "");
            if (has(spec, Overlay::area) && n >= 3) {
                std::vector<dvec2> a, b;
                for (std::size_t i = 0; i < n; ++i) {
                    a.push_back({t.q(i, 0), t.v(i, 0)});
                    b.push_back({t.q(i, t.samples() - 1), t.v(i, t.samples() - 1)});
                }
                a = convex_hull(a), b = convex_hull(b);
                const double ratio = polygon_area(b) / polygon_area(a);
                p.fills.push_back({a, plot::with_alpha(theme.muted, 0.18f),
                                   render::LineStyle{.width = 1.5f, .color = theme.muted}});
                p.fills.push_back(
                    {b, plot::with_alpha(col, 0.3f), render::LineStyle{.width = 2, .color = col}});
                const double det = analysis::analyse_step(*run->spec.scheme, dt, start.m[0],
                                                          start.k[0], start.c[0])
                                       .determinant;
                char buf[160];
                std::snprintf(buf, sizeof buf, "area \u00d7 %.3f  (det M^{n} = %.3f)", ratio,
                              std::pow(det, static_cast<double>(t.step(t.samples() - 1))));
                p.notes.push_back({buf,
                                   {0.03, 0.04 + 0.07 * static_cast<double>(p.notes.size())},
                                   false,
                                   text::HAlign::left,
                                   text::VAlign::top,
                                   col,
                                   0});
            }
            const float width =
                many ? std::clamp(6.0f / std::sqrt(static_cast<float>(n)), 0.6f, 2.5f)
                     : theme.line_width;
            const float alpha =
                many ? std::clamp(12.0f / std::sqrt(static_cast<float>(n)), 0.12f, 1.0f) : 1.0f;
            const std::size_t orbit_springs = has(spec, Overlay::area) ? 0 : n;
            const double now = t.t(t.samples() - 1);
            const double trail = animation && animation->trail ? *animation->trail : 0;
            // pieces of at least two samples, so that they start at distinct samples
            const bool grow = grows_in_pieces(animation, t);
            if (grow) {
                // an orbit that only grows: drawn in pieces that later frames keep
                if (orbit_springs > 0)
                    *finished = std::min(*finished, finished_pieces(*animation, t));
                for (std::size_t i = 0; i < orbit_springs; ++i) {
                    for (std::int64_t m = 0;; ++m) {
                        const std::size_t from = piece_start(*animation, t, m);
                        if (from + 1 >= t.samples()) break;
                        // a piece whose samples were dropped is in the frames' layer already;
                        // the first keeps its legend entry
                        if (!t.held(from) || !t.held(from + 1)) {
                            if (i == 0 && m == 0) {
                                plot::Series ser;
                                ser.color = many ? blend_over(col, alpha, theme) : col;
                                ser.width = width;
                                ser.chunk = 0;
                                ser.label = label;
                                pieces.push_back(std::move(ser));
                            }
                            continue;
                        }
                        const std::size_t to =
                            std::min(piece_start(*animation, t, m + 1), t.samples() - 1);
                        plot::Series ser;
                        ser.points.reserve(to - from + 1);
                        for (std::size_t smp = from; smp <= to; ++smp)
                            ser.points.push_back({t.q(i, smp), t.v(i, smp)});
                        ser.color = many ? blend_over(col, alpha, theme) : col;
                        ser.width = width;
                        ser.chunk = static_cast<int>(m);
                        if (i == 0 && m == 0) ser.label = label;
                        pieces.push_back(std::move(ser));
                    }
                }
            }
            for (std::size_t i = 0; i < orbit_springs && !grow; ++i) {
                plot::Series ser;
                ser.points.reserve(t.samples());
                for (std::size_t smp = 0; smp < t.samples(); ++smp) {
                    if (trail > 0) {
                        // a trail fades linearly to the panel over `trail` simulated seconds
                        const double age = now - t.t(smp);
                        if (age > trail && smp + 1 < t.samples() && now - t.t(smp + 1) > trail)
                            continue;
                        const float fade =
                            static_cast<float>(std::clamp(1.0 - age / trail, 0.0, 1.0));
                        ser.colors.push_back(blend_over(col, alpha * fade, theme));
                    }
                    ser.points.push_back({t.q(i, smp), t.v(i, smp)});
                }
                // Many orbits: the colour pre-blended over the panel, drawn opaque (translucent
                // polylines cost a depth pass each on the Canvas).
                ser.color = many ? blend_over(col, alpha, theme) : col;
                ser.width = width;
                if (i == 0) ser.label = label;
                p.series.push_back(std::move(ser));
            }
            if (animation && animation->markers && n <= kMaxCurrentMarkers) {
                plot::Markers now_at;
                for (std::size_t i = 0; i < n; ++i) {
                    const dvec2 q{t.q(i, t.samples() - 1), t.v(i, t.samples() - 1)};
                    if (std::isfinite(q.x) && std::isfinite(q.y)) now_at.points.push_back(q);
                }
                const float size = many ? 7.0f : 15.0f;
                now_at.style = {render::MarkerShape::disc, size, col, theme.text,
                                many ? 0.0f : 2.0f};
                p.markers.push_back(std::move(now_at));
            }
            if (has(spec, Overlay::exact) && n <= kMaxExactOrbits) {
                for (std::size_t i = 0; i < n; ++i) {
                    plot::Series ex;
                    ex.points = exact_orbit(start.m[i], start.k[i], start.c[i],
                                            {t.q(i, 0), t.v(i, 0)}, duration);
                    ex.color = theme.text;
                    ex.width = 2;
                    ex.dash = 10, ex.gap = 8;
                    if (!exact_labelled) ex.label = "exact", exact_labelled = true;
                    p.series.insert(p.series.begin(), std::move(ex));
                }
            }
            const bool se = sc == "symplectic-euler", seq = sc == "symplectic-euler-q";
            if (has(spec, Overlay::modified_ellipse) && (se || seq) && n <= kMaxExactOrbits) {
                for (std::size_t i = 0; i < n; ++i) {
                    plot::Series el;
                    el.points =
                        modified_ellipse(start.m[i], start.k[i], dt, {t.q(i, 0), t.v(i, 0)}, seq);
                    el.color = plot::with_alpha(col, 0.9f);
                    el.width = 2;
                    el.dash = 4, el.gap = 6;
                    if (!ellipse_labelled) el.label = "conserved ellipse", ellipse_labelled = true;
                    p.series.push_back(std::move(el));
                }
            }
            if (has(spec, Overlay::start_end) && n <= kMaxExactOrbits) {
                plot::Markers a, b;
                for (std::size_t i = 0; i < n; ++i) {
                    a.points.push_back({t.q(i, 0), t.v(i, 0)});
                    b.points.push_back({t.q(i, t.samples() - 1), t.v(i, t.samples() - 1)});
                }
                a.style = {render::MarkerShape::disc, 13,
                           theme.panel.a > 0 ? theme.panel : theme.background, theme.text, 2.5f};
                b.style = {render::MarkerShape::disc, 13, col, theme.text, 1.5f};
                p.markers.push_back(std::move(a));
                p.markers.push_back(std::move(b));
            }
            if (has(spec, Overlay::arrows) && n <= kMaxExactOrbits && t.samples() > 8) {
                const std::size_t per = std::max<std::size_t>(1, t.samples() / 6);
                for (std::size_t i = 0; i < n; ++i)
                    for (std::size_t smp = per / 2; smp + 1 < t.samples(); smp += per) {
                        const dvec2 a{t.q(i, smp), t.v(i, smp)},
                            b{t.q(i, smp + 1), t.v(i, smp + 1)};
                        if (!std::isfinite(b.x) || !std::isfinite(b.y)) break;
                        // a short arrow along the orbit's direction, 4% of the window long
                        const dvec2 d = b - a;
                        const double qs = p.x.limits->second - p.x.limits->first;
                        const double vs = p.y.limits->second - p.y.limits->first;
                        const double len = std::hypot(d.x / qs, d.y / vs);
                        if (len <= 0) continue;
                        p.arrows.push_back({a, a + d * (0.04 / len), col, 2.5f, 16});
                    }
            }
            // what leaves the window, and divergence
            double worst = 0;
            for (std::size_t i = 0; i < n; ++i) worst = std::max(worst, t.max_abs_q(i));
            if (!spec.x_limits && worst > p.x.limits->second) {
                char buf[160];
                std::snprintf(buf, sizeof buf, "off the window: |q| reaches %.3g", worst);
                p.notes.push_back({buf,
                                   {0.03, 0.96 - 0.07 * static_cast<double>(p.notes.size())},
                                   false,
                                   text::HAlign::left,
                                   text::VAlign::bottom,
                                   col,
                                   0});
            }
            if (has(spec, Overlay::divergence) && run->result.diverged() > 0) {
                char buf[160];
                std::snprintf(buf, sizeof buf, "%s diverged at t = %.4g s", title_of(sc).c_str(),
                              static_cast<double>(first_nonfinite(run->result)) * dt);
                p.notes.push_back({buf,
                                   {0.97, 0.96 - 0.07 * static_cast<double>(p.notes.size())},
                                   false,
                                   text::HAlign::right,
                                   text::VAlign::bottom,
                                   col,
                                   0});
            }
        }
    }
    for (plot::Series& ser : pieces) p.series.push_back(std::move(ser));
    return p;
}

plot::Panel time_panel(const Instance& in, const std::vector<sim::BatchRun>& runs,
                       const plot::Theme& theme, bool energy, const scene::Animation* animation,
                       int* finished) {
    const scene::Panel& spec = in.spec;
    plot::Panel p;
    p.title = in.title;
    p.x.label = spec.x_label.empty() ? "time t [s]" : spec.x_label;
    p.y.label =
        spec.y_label.empty() ? (energy ? "energy E / E_0" : "position q [m]") : spec.y_label;
    p.y.log = energy && spec.log_y;
    p.legend = spec.legend;
    p.legend_corner = plot::Corner::top_left;
    if (spec.x_limits) p.x.limits = std::pair{(*spec.x_limits)[0], (*spec.x_limits)[1]};
    if (spec.y_limits) p.y.limits = std::pair{(*spec.y_limits)[0], (*spec.y_limits)[1]};
    bool exact_done = false;
    double t_end = 0;
    std::vector<plot::Series> pieces;  ///< the growing curves' pieces, drawn after the rest
    for (const auto& sc : in.schemes) {
        for (double dt : in.dts) {
            const sim::BatchRun* run = find_run(runs, sc, dt);
            if (!run) continue;
            const Samples t(*run);
            const auto& e = run->final_state;
            const double m = e.m[0], k = e.k[0], c = e.c[0];
            const double e0 = analysis::energy(m, k, t.q(0, 0), t.v(0, 0));
            const auto y_of = [&](std::size_t smp) {
                return energy ? analysis::energy(m, k, t.q(0, smp), t.v(0, smp)) / e0 : t.q(0, smp);
            };
            plot::Series ser;
            ser.color = plot::scheme_color(sc);
            ser.width = theme.line_width;
            ser.label = title_of(sc) + (in.dts.size() > 1 ? ", \\Delta t = " + dt_text(dt) : "");
            t_end = std::max(t_end, t.t(t.samples() - 1));
            if (time_panel_grows(spec, animation, t)) {
                // a curve that only grows under fixed axes: in pieces that later frames keep, as
                // the phase panels' orbits (the first keeps the legend entry)
                *finished = std::min(*finished, finished_pieces(*animation, t));
                for (std::int64_t mp = 0;; ++mp) {
                    const std::size_t from = piece_start(*animation, t, mp);
                    if (from + 1 >= t.samples()) break;
                    plot::Series piece;
                    piece.color = ser.color, piece.width = ser.width;
                    piece.chunk = static_cast<int>(mp);
                    if (mp == 0) piece.label = ser.label;
                    if (t.held(from) && t.held(from + 1)) {
                        const std::size_t to =
                            std::min(piece_start(*animation, t, mp + 1), t.samples() - 1);
                        piece.points.reserve(to - from + 1);
                        for (std::size_t smp = from; smp <= to; ++smp)
                            piece.points.push_back({t.t(smp), y_of(smp)});
                    } else if (mp != 0) {
                        continue;  // in the frames' layer already
                    }
                    pieces.push_back(std::move(piece));
                }
            } else {
                ser.points.reserve(t.samples());
                for (std::size_t smp = 0; smp < t.samples(); ++smp)
                    ser.points.push_back({t.t(smp), y_of(smp)});
                p.series.push_back(std::move(ser));  // its colour is read below: a POD
            }
            if (has(spec, Overlay::exact) && !exact_done) {
                plot::Series ex;
                const double duration = t.t(t.samples() - 1);
                for (int i = 0; i <= 2000; ++i) {
                    const double tt = duration * i / 2000;
                    const auto y = analysis::exact_state(m, k, c, {t.q(0, 0), t.v(0, 0)}, tt);
                    ex.points.push_back({tt, energy ? analysis::energy(m, k, y.q, y.v) / e0 : y.q});
                }
                ex.color = theme.text;
                ex.width = 2;
                ex.dash = 10, ex.gap = 8;
                ex.label = "exact";
                p.series.insert(p.series.begin(), std::move(ex));
                exact_done = true;
            }
            if (has(spec, Overlay::divergence) && run->result.diverged() > 0) {
                char buf[160];
                std::snprintf(buf, sizeof buf, "%s diverged at t = %.4g s", title_of(sc).c_str(),
                              static_cast<double>(first_nonfinite(run->result)) * dt);
                p.notes.push_back({buf,
                                   {0.03, 0.96 - 0.07 * static_cast<double>(p.notes.size())},
                                   false,
                                   text::HAlign::left,
                                   text::VAlign::bottom,
                                   ser.color,
                                   0});
            }
        }
    }
    for (plot::Series& piece : pieces) p.series.push_back(std::move(piece));
    if (!p.x.limits && t_end > 0) p.x.limits = std::pair{0.0, t_end};
    if (energy && !p.y.limits && !p.y.log) {
        // keep a diverging energy from squashing the others: clip at 3x the start
        double hi = 1.05;
        for (const auto& ser : p.series)
            for (const auto& pt : ser.points)
                if (std::isfinite(pt.y)) hi = std::max(hi, std::min(pt.y, 3.0));
        p.y.limits = std::pair{0.0, hi * 1.05};
    }
    return p;
}

/// |R(z)| of a scheme at complex z = lambda dt, from its step matrix on the spring whose
/// eigenvalues are lambda and its conjugate (w2 = |lambda|^2, c/m = -2 Re lambda).
double growth(const sim::Scheme& scheme, double x, double y) {
    return analysis::analyse_step(scheme, 1.0, 1.0, x * x + y * y, -2 * x).spectral_radius;
}

plot::Panel stability_panel(const scene::Scene& s, const Instance& in, const plot::Theme& theme) {
    const scene::Panel& spec = in.spec;
    plot::Panel p;
    p.title = in.title;
    p.x.label = spec.x_label.empty() ? "Re(\\lambda\\Delta t)" : spec.x_label;
    p.y.label = spec.y_label.empty() ? "Im(\\lambda\\Delta t)" : spec.y_label;
    p.legend = spec.legend;
    const auto xl =
        spec.x_limits ? std::pair{(*spec.x_limits)[0], (*spec.x_limits)[1]} : std::pair{-4.0, 1.5};
    const auto yl =
        spec.y_limits ? std::pair{(*spec.y_limits)[0], (*spec.y_limits)[1]} : std::pair{-3.5, 3.5};
    p.x.limits = xl, p.y.limits = yl;
    p.aspect = 1.0;
    // axes through the origin
    p.series.push_back(
        {{{xl.first, 0}, {xl.second, 0}}, {}, plot::with_alpha(theme.muted, 0.6f), 1.5f, 0, 0, ""});
    p.series.push_back(
        {{{0, yl.first}, {0, yl.second}}, {}, plot::with_alpha(theme.muted, 0.6f), 1.5f, 0, 0, ""});
    const int nx = 221, ny = 281;
    std::vector<double> g(static_cast<std::size_t>(nx * ny));
    for (const auto& sc : in.schemes) {
        const sim::SchemePtr scheme = sim::find_scheme(sc);
        auto X = [&](int i) { return xl.first + (xl.second - xl.first) * i / (nx - 1); };
        auto Y = [&](int j) { return yl.first + (yl.second - yl.first) * j / (ny - 1); };
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i)
                g[static_cast<std::size_t>(j * nx + i)] = growth(*scheme, X(i), Y(j)) - 1;
        // marching squares on |R| - 1 = 0
        plot::Series contour;
        contour.color = plot::scheme_color(sc);
        contour.width = theme.line_width;
        contour.label = title_of(sc);
        const dvec2 nan(std::nan(""), std::nan(""));
        for (int j = 0; j + 1 < ny; ++j)
            for (int i = 0; i + 1 < nx; ++i) {
                const double v[4] = {g[static_cast<std::size_t>(j * nx + i)],
                                     g[static_cast<std::size_t>(j * nx + i + 1)],
                                     g[static_cast<std::size_t>((j + 1) * nx + i + 1)],
                                     g[static_cast<std::size_t>((j + 1) * nx + i)]};
                const dvec2 c[4] = {
                    {X(i), Y(j)}, {X(i + 1), Y(j)}, {X(i + 1), Y(j + 1)}, {X(i), Y(j + 1)}};
                dvec2 hit[4];
                int n = 0;
                for (int e = 0; e < 4; ++e) {
                    const double a = v[e], b = v[(e + 1) % 4];
                    if ((a <= 0) != (b <= 0)) {
                        const double f = a / (a - b);
                        hit[n++] = c[e] + (c[(e + 1) % 4] - c[e]) * f;
                    }
                }
                for (int h = 0; h + 1 < n; h += 2) {
                    contour.points.push_back(hit[h]);
                    contour.points.push_back(hit[h + 1]);
                    contour.points.push_back(nan);
                }
            }
        p.series.push_back(std::move(contour));
    }
    // the springs' z = +-i omega dt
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
    p.markers.push_back(std::move(mk));
    p.notes.push_back({"stable where |R(\\lambda\\Delta t)| \\le 1",
                       {0.03, 0.04},
                       false,
                       text::HAlign::left,
                       text::VAlign::top,
                       theme.muted,
                       0});
    return p;
}

plot::Panel convergence_panel(const scene::Scene& s, const Instance& in, const plot::Theme& theme) {
    const scene::Panel& spec = in.spec;
    plot::Panel p;
    p.title = in.title;
    p.x.label = spec.x_label.empty() ? "time step \\Delta t [s]" : spec.x_label;
    p.y.label = spec.y_label.empty() ? "global error at T [m]" : spec.y_label;
    p.x.log = p.y.log = true;
    p.legend = spec.legend;
    p.legend_corner = plot::Corner::bottom_right;
    const double m = s.model.m[0], k = s.model.k[0], c = s.model.c[0];
    const auto states = scene::initial_states(s);
    const analysis::State start{states[0].q, states[0].v};
    const double T = spec.convergence_duration;
    const int np = spec.convergence_points;
    for (const auto& sc : in.schemes) {
        const sim::SchemePtr scheme = sim::find_scheme(sc);
        std::vector<analysis::ConvergencePoint> pts;
        plot::Series ser;
        for (int i = 0; i < np; ++i) {
            const double dt_try =
                spec.convergence_dt[1] * std::pow(spec.convergence_dt[0] / spec.convergence_dt[1],
                                                  static_cast<double>(i) / (np - 1));
            const long steps = std::max(1L, std::lround(T / dt_try));
            const double dt = T / static_cast<double>(steps);
            const double err = analysis::global_error(*scheme, m, k, c, start, T, steps);
            if (std::isfinite(err) && err > 1e-13 && err < 1e3) {
                pts.push_back({dt, err});
                ser.points.push_back({dt, err});
            }
        }
        ser.color = plot::scheme_color(sc);
        ser.width = theme.line_width;
        char buf[128];
        const double slope = pts.size() >= 2 ? analysis::fit_loglog_slope(pts) : std::nan("");
        std::snprintf(buf, sizeof buf, "%s: slope %.2f", title_of(sc).c_str(), slope);
        ser.label = buf;
        plot::Markers mk;
        mk.points = ser.points;
        mk.style = {render::MarkerShape::disc, 8, ser.color, {0, 0, 0, 0}, 0};
        p.series.push_back(std::move(ser));
        p.markers.push_back(std::move(mk));
    }
    return p;
}

}  // namespace

plot::Theme scene_theme(const scene::Scene& s) {
    switch (s.figure.theme) {
        case scene::Theme::dark:
            return plot::make_theme("dark");
        case scene::Theme::transparent:
            return plot::make_theme("transparent");
        case scene::Theme::light:
            break;
    }
    return plot::make_theme("light");
}

std::pair<double, double> exact_amplitudes(double m, double k, double q0, double v0) {
    const double e = analysis::energy(m, k, q0, v0);
    return {std::sqrt(2 * e / k), std::sqrt(2 * e / m)};
}

std::vector<glm::dvec2> convex_hull(std::vector<glm::dvec2> pts) {
    std::sort(pts.begin(), pts.end(),
              [](dvec2 a, dvec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
    if (pts.size() < 3) return pts;
    auto cross = [](dvec2 o, dvec2 a, dvec2 b) {
        return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
    };
    std::vector<dvec2> h(2 * pts.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
        while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
        h[k++] = pts[i];
    }
    for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
        while (k >= t && cross(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
        h[k++] = pts[i - 1];
    }
    h.resize(k - 1);
    return h;
}

double polygon_area(const std::vector<glm::dvec2>& poly) {
    double a = 0;
    for (std::size_t i = 0; i < poly.size(); ++i) {
        const dvec2 p = poly[i], q = poly[(i + 1) % poly.size()];
        a += p.x * q.y - q.x * p.y;
    }
    return 0.5 * std::abs(a);
}

std::vector<sim::BatchRun> simulate_scene(const scene::Scene& s, bool every_step,
                                          core::StopToken stop) {
    const sim::Ensemble initial = scene::make_ensemble(s);
    std::vector<sim::RunSpec> specs;
    for (const auto& name : s.sim.schemes)
        for (double dt : s.sim.dt) specs.push_back({sim::find_scheme(name), dt});
    std::vector<sim::BatchRun> out;
    for (const sim::RunSpec& spec : specs) {
        sim::RunParams p = scene::run_params(s, spec.dt);
        if (every_step) p.every = 1;
        p.stop = stop;
        auto one = sim::run_batch({spec}, initial, p);
        out.push_back(std::move(one.front()));
    }
    return out;
}

SceneFigure build_scene_figure(const scene::Scene& s, const std::vector<sim::BatchRun>& runs) {
    const plot::Theme theme = scene_theme(s);
    SceneFigure out;
    out.figure.title = s.figure.title;
    out.figure.subtitle = s.figure.subtitle;
    out.figure.rows = s.figure.rows;
    out.figure.columns = s.figure.columns;
    out.figure.share_x = s.figure.share_x;
    out.figure.share_y = s.figure.share_y;
    for (const Instance& in : expand_panels(s)) {
        switch (in.spec.kind) {
            case PanelKind::phase:
                out.figure.panels.push_back(phase_panel(
                    in, runs, theme, s.animation ? &*s.animation : nullptr, &out.finished_pieces));
                break;
            case PanelKind::energy:
            case PanelKind::position:
                out.figure.panels.push_back(
                    time_panel(in, runs, theme, in.spec.kind == PanelKind::energy,
                               s.animation ? &*s.animation : nullptr, &out.finished_pieces));
                break;
            case PanelKind::stability:
                out.figure.panels.push_back(stability_panel(s, in, theme));
                break;
            case PanelKind::convergence:
                out.figure.panels.push_back(convergence_panel(s, in, theme));
                break;
        }
        out.contents.push_back({in.spec.kind, in.schemes, in.dts});
    }
    // An animation's legend stays in its panel kind's corner: moving to where fewer curves
    // are would make it jump between frames, and a frame must not depend on dropped samples.
    if (s.animation) {
        for (plot::Panel& p : out.figure.panels) p.legend_moves = false;
    }
    if (s.animation && s.animation->label && !out.figure.panels.empty()) {
        double now = 0;
        for (const sim::BatchRun& r : runs) {
            const Samples t(r);
            if (t.samples() > 0) now = std::max(now, t.t(t.samples() - 1));
        }
        char buf[64];
        std::snprintf(buf, sizeof buf, "t = %.2f s", now);
        // top right, unless the legend is there
        plot::Panel& first = out.figure.panels.front();
        const bool top = !first.legend || first.legend_corner != plot::Corner::top_right;
        first.notes.push_back({buf,
                               {0.97, top ? 0.04 : 0.96},
                               false,
                               text::HAlign::right,
                               top ? text::VAlign::top : text::VAlign::bottom,
                               theme.text,
                               0});
    }
    return out;
}

std::vector<std::size_t> samples_needed_from(const scene::Scene& s,
                                             const std::vector<sim::BatchRun>& runs,
                                             int layer_pieces) {
    const std::vector<std::size_t> any(runs.size(), 0);
    if (!s.animation) return any;
    const scene::Animation& a = *s.animation;
    const double trail = a.trail ? *a.trail : 0;
    // runs no panel shows: the running label reads their last sample
    std::vector<std::size_t> need;
    for (const sim::BatchRun& r : runs) need.push_back(Samples(r).samples() - 1);
    std::vector<bool> shown(runs.size(), false);
    bool under_changes = false, grows = false;
    for (const Instance& in : expand_panels(s)) {
        const scene::Panel& spec = in.spec;
        if (spec.kind == PanelKind::energy || spec.kind == PanelKind::position) {
            // the first spring's curve, in pieces when nothing under it changes
            for (const auto& sc : in.schemes)
                for (double dt : in.dts) {
                    const sim::BatchRun* run = find_run(runs, sc, dt);
                    if (!run) continue;
                    const auto r = static_cast<std::size_t>(run - runs.data());
                    const Samples t(*run);
                    if (!time_panel_grows(spec, &a, t)) return any;
                    grows = true;
                    const std::size_t from =
                        layer_pieces < 0
                            ? 0
                            : std::min(t.samples() - 1, piece_start(a, t, layer_pieces));
                    need[r] = shown[r] ? std::min(need[r], from) : from;
                    shown[r] = true;
                }
            continue;
        }
        if (spec.kind != PanelKind::phase) continue;
        const sim::BatchRun* first = nullptr;
        for (const auto& sc : in.schemes)
            for (double dt : in.dts)
                if (!first) first = find_run(runs, sc, dt);
        if (!first) continue;
        const Samples t0(*first);
        const double duration = t0.t(t0.samples() - 1);
        for (const auto& sc : in.schemes) {
            for (double dt : in.dts) {
                const sim::BatchRun* run = find_run(runs, sc, dt);
                if (!run) continue;
                const auto r = static_cast<std::size_t>(run - runs.data());
                const Samples t(*run);
                const sim::Ensemble& e = run->final_state;
                const std::size_t n = e.size();
                if (has(spec, Overlay::arrows) && n <= kMaxExactOrbits) return any;
                if (has(spec, Overlay::area) && n >= 3) under_changes = true;
                if (has(spec, Overlay::exact) && n <= kMaxExactOrbits) {
                    // the exact orbit spans one period when undamped, else the whole run
                    for (std::size_t i = 0; i < n; ++i)
                        if (e.c[i] != 0 ||
                            duration < 2 * std::numbers::pi / std::sqrt(e.k[i] / e.m[i]))
                            under_changes = true;
                }
                const bool grow = grows_in_pieces(&a, t);
                std::size_t from = t.samples() - 1;  // markers, start and end, area: the last
                if (!has(spec, Overlay::area) && n > 0) {
                    if (grow) {
                        grows = true;
                        from =
                            layer_pieces < 0 ? 0 : std::min(from, piece_start(a, t, layer_pieces));
                    } else if (trail > 0) {
                        // a trail skips the samples whose successor is older than `trail`
                        const double now = t.t(t.samples() - 1);
                        std::size_t k = t.samples() - 1;
                        while (k > 0 && t.held(k - 1) && now - t.t(k) <= trail) --k;
                        from = std::min(from, k);
                    } else {
                        from = 0;  // the whole orbit
                    }
                }
                need[r] = shown[r] ? std::min(need[r], from) : from;
                shown[r] = true;
            }
        }
    }
    if (grows && under_changes) return any;
    return need;
}

std::vector<sim::BatchRun> runs_until(const scene::Scene& s,
                                      const std::vector<sim::BatchRun>& every_step, double t) {
    std::vector<sim::BatchRun> out;
    out.reserve(every_step.size());
    for (const sim::BatchRun& full : every_step) {
        const sim::Trajectory& src = full.trajectory;
        assert(src.every() == 1);
        const std::int64_t last = src.step(src.samples() - 1);
        const std::int64_t steps =
            std::clamp<std::int64_t>(std::llround(t / full.spec.dt), 0, last);
        sim::BatchRun r;
        r.spec = full.spec;
        r.trajectory.reset(src.springs(), steps, s.sim.every, full.spec.dt);
        for (std::size_t smp = 0; smp < r.trajectory.samples(); ++smp) {
            const auto row = static_cast<std::size_t>(r.trajectory.step(smp));
            std::copy_n(src.q_row(row), src.stride(), r.trajectory.q_row(smp));
            std::copy_n(src.v_row(row), src.stride(), r.trajectory.v_row(smp));
        }
        r.final_state = full.final_state;
        const std::size_t end = r.trajectory.samples() - 1;
        for (std::size_t i = 0; i < r.final_state.size(); ++i) {
            r.final_state.q[i] = r.trajectory.q(i, end);
            r.final_state.v[i] = r.trajectory.v(i, end);
        }
        r.result = full.result;
        for (std::int64_t& st : r.result.nonfinite_step)
            if (st > steps) st = -1;
        out.push_back(std::move(r));
    }
    return out;
}

}  // namespace phasespace::figure

#include "figure/phase_panel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>

#include "analysis/exact.h"
#include "analysis/invariants.h"
#include "figure/area.h"
#include "figure/pieces.h"
#include "figure/portrait.h"
#include "figure/samples.h"
#include "figure/schemes.h"
#include "plot/colormap.h"

namespace phasespace::figure {
namespace {

using glm::dvec2;
using scene::Overlay;

constexpr std::size_t kMaxCurrentMarkers = 256;  ///< animation: current-state markers per run

/// `c` at opacity `alpha` over the panel background, as an opaque colour.
plot::Color blend_over(plot::Color c, float alpha, const plot::Theme& theme) {
    const plot::Color under = theme.panel.a > 0        ? theme.panel
                              : theme.background.a > 0 ? theme.background
                                                       : theme.slide;
    return {under.r + (c.r - under.r) * alpha, under.g + (c.g - under.g) * alpha,
            under.b + (c.b - under.b) * alpha, 1.0f};
}

/// The values of the spring parameter `by` (not none) of each spring.
const std::vector<double>& parameter_values(const sim::Ensemble& e, scene::ColorBy by) {
    return by == scene::ColorBy::m ? e.m : by == scene::ColorBy::k ? e.k : e.c;
}

/// A window around the exact orbits of the runs' springs, so a diverging run cannot squash
/// the rest; what leaves it is clipped and noted.
std::pair<std::pair<double, double>, std::pair<double, double>> phase_window(
    const sim::Ensemble& e) {
    double qa = 0, va = 0;
    for (std::size_t i = 0; i < e.size(); ++i) {
        // a general force law has no exact orbit: the initial states (window = "orbits" fits
        // the runs)
        const auto [aq, av] = e.general_force()
                                  ? std::pair{std::abs(e.q[i]), std::abs(e.v[i])}
                                  : analysis::exact_amplitudes(e.m[i], e.k[i], e.q[i], e.v[i]);
        qa = std::max(qa, aq), va = std::max(va, av);
    }
    if (qa == 0) qa = 1;
    if (va == 0) va = 1;
    const double f = 1.45;
    return {{-f * qa, f * qa}, {-f * va, f * va}};
}

/// window = "orbits": a window around everything the panel's runs draw (their finite samples
/// and the exact window), symmetric about the origin, with a 12 % margin.
std::pair<std::pair<double, double>, std::pair<double, double>> orbits_window(
    const PanelInstance& in, const std::vector<sim::BatchRun>& runs,
    std::pair<std::pair<double, double>, std::pair<double, double>> exact) {
    double qa = exact.first.second / 1.45, va = exact.second.second / 1.45;
    for (const auto& sc : in.schemes)
        for (double dt : in.dts)
            if (const sim::BatchRun* run = find_run(runs, sc, dt)) {
                const Samples t(*run);
                for (std::size_t i = 0; i < run->final_state.size(); ++i)
                    for (std::size_t s = 0; s < t.samples(); ++s) {
                        if (!t.held(s)) continue;
                        const double q = t.q(i, s), v = t.v(i, s);
                        if (std::isfinite(q) && std::isfinite(v))
                            qa = std::max(qa, std::abs(q)), va = std::max(va, std::abs(v));
                    }
            }
    const double f = 1.12;
    return {{-f * qa, f * qa}, {-f * va, f * va}};
}

/// The colour bar of a panel that maps `by` to colour.
plot::ColorBar parameter_bar(const sim::Ensemble& e, scene::ColorBy by) {
    const std::vector<double>& v = parameter_values(e, by);
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    const char* label = by == scene::ColorBy::m   ? "mass m [kg]"
                        : by == scene::ColorBy::k ? "stiffness k [N/m]"
                                                  : "damping c [N s/m]";
    return {*lo, *hi, label, false};
}

/// The rows and columns of the flow field's arrows over the window.
constexpr int kFlowGrid = 13;

/// Arrows of the vector field (q', v') of the first spring on a kFlowGrid x kFlowGrid grid over
/// the window, scaled so that the longest spans 0.6 of a grid cell.
void add_flow_field(plot::Panel& p, const sim::Ensemble& start, const plot::Theme& theme) {
    const auto [q0, q1] = *p.x.limits;
    const auto [v0, v1] = *p.y.limits;
    const double m = start.m[0], k = start.k[0], c = start.c[0];
    const int g = kFlowGrid;
    double vmax = 0;
    for (int i = 0; i < g; ++i)
        for (int j = 0; j < g; ++j) {
            const double q = q0 + (q1 - q0) * (i + 0.5) / g, v = v0 + (v1 - v0) * (j + 0.5) / g;
            vmax = std::max(vmax, std::hypot(v / (q1 - q0), (-(k * q + c * v) / m) / (v1 - v0)));
        }
    for (int i = 0; i < g; ++i)
        for (int j = 0; j < g; ++j) {
            const double q = q0 + (q1 - q0) * (i + 0.5) / g, v = v0 + (v1 - v0) * (j + 0.5) / g;
            const double dq = v, dv = -(k * q + c * v) / m;
            const double len = 0.6 / g / vmax;  // in window fractions
            p.arrows.push_back({{q, v}, {q + dq * len, v + dv * len}, theme.faint, 1.5f, 8});
        }
}

/// The notes' first sketch over the window: the axes q = 0 and v = 0 with what happens on them,
/// and two arrows from the first spring's exact orbit, one outward ("gaining energy") and one
/// inward ("losing energy"): the energy (m v^2 + k q^2) / 2 is constant on the orbit's ellipse
/// and grows with its size.
void add_energy_sketch(plot::Panel& p, const sim::Ensemble& start, const plot::Theme& theme) {
    const auto [q0, q1] = *p.x.limits;
    const auto [v0, v1] = *p.y.limits;
    const render::LineStyle axis{.width = 1.5f, .color = theme.frame};
    plot::Series qaxis, vaxis;
    // far beyond the window, which equal aspect may still widen; clipped to the panel
    qaxis.points = {{20 * q0, 0}, {20 * q1, 0}};
    vaxis.points = {{0, 20 * v0}, {0, 20 * v1}};
    for (plot::Series* s : {&qaxis, &vaxis}) {
        s->color = axis.color;
        s->width = axis.width;
        p.series.insert(p.series.begin(), std::move(*s));
    }
    const plot::Color ink = theme.text;
    p.notes.push_back({"v = 0: turning points, |q| largest",
                       {q1 - 0.02 * (q1 - q0), 0.02 * (v1 - v0)},
                       true,
                       text::HAlign::right,
                       text::VAlign::bottom,
                       ink,
                       0});
    // off the v axis, and between the flow field's first two rows of arrows: the first row's
    // arrow in the middle column starts on the axis and points right, under where the label
    // would otherwise begin
    p.notes.push_back({"q = 0: spring relaxed, |v| largest",
                       {0.02 * (q1 - q0), v1 - (v1 - v0) / kFlowGrid},
                       true,
                       text::HAlign::left,
                       text::VAlign::middle,
                       ink,
                       0});
    const auto [aq, av] =
        analysis::exact_amplitudes(start.m[0], start.k[0], start.q[0], start.v[0]);
    const double s = std::sqrt(0.5);
    const dvec2 out_at{aq * s, av * s}, in_at{-aq * s, -av * s};
    const plot::Color gain = scheme_color("forward-euler", theme),
                      lose = scheme_color("backward-euler", theme);
    p.arrows.push_back({out_at, out_at * 1.3, gain, 3.0f, 16});
    p.arrows.push_back({in_at, in_at * 0.7, lose, 3.0f, 16});
    p.notes.push_back({"outward = gaining energy", out_at * 1.33, true, text::HAlign::left,
                       text::VAlign::bottom, gain, 0});
    p.notes.push_back({"inward = losing energy", in_at * 1.04, true, text::HAlign::right,
                       text::VAlign::top, lose, 0});
}

/// What the runs of one phase panel share while they are added.
struct PhaseContext {
    const PanelInstance& in;
    const plot::Theme& theme;
    const scene::Animation* animation;
    const sim::Ensemble& start;  ///< the springs and their initial states
    double duration;             ///< of the first run [s]
    int* finished;
    std::vector<plot::Series> pieces;  ///< the growing orbits' pieces, drawn after the rest
    bool exact_labelled = false, ellipse_labelled = false;

    std::size_t n() const { return start.size(); }
    bool many() const { return start.size() > 1; }
    bool per_spring_overlays() const { return start.size() <= kMaxExactOrbits; }
};

/// How one run's orbits are drawn: many orbits thinner and fainter.
struct OrbitStyle {
    plot::Color color;  ///< the scheme's
    float width, alpha;
    std::string label;

    /// Many orbits: the colour pre-blended over the panel, drawn opaque (translucent polylines
    /// cost a depth pass each on the Canvas).
    plot::Color line_color(const PhaseContext& ctx) const {
        return ctx.many() ? blend_over(color, alpha, ctx.theme) : color;
    }
};

OrbitStyle orbit_style(const PhaseContext& ctx, const std::string& scheme, double dt) {
    const float n = static_cast<float>(ctx.n());
    OrbitStyle s;
    s.color = scheme_color(scheme, ctx.theme);
    s.width = ctx.many() ? std::clamp(6.0f / std::sqrt(n), 0.6f, 2.5f) : ctx.theme.line_width;
    s.alpha = ctx.many() ? std::clamp(12.0f / std::sqrt(n), 0.12f, 1.0f) : 1.0f;
    s.label = run_label(ctx.in, scheme, dt);
    return s;
}

/// An orbit that only grows, in pieces that later frames keep: pieces whose samples were
/// dropped are in the frames' layer already (the first keeps its legend entry).
void add_orbit_pieces(PhaseContext& ctx, const Samples& t, std::size_t springs,
                      const OrbitStyle& style) {
    const scene::Animation& a = *ctx.animation;
    if (springs > 0) *ctx.finished = std::min(*ctx.finished, finished_pieces(a, t));
    for (std::size_t i = 0; i < springs; ++i) {
        for (std::int64_t m = 0;; ++m) {
            const std::size_t from = piece_start(a, t, m);
            if (from + 1 >= t.samples()) break;
            plot::Series ser;
            ser.color = style.line_color(ctx);
            ser.width = style.width;
            ser.chunk = static_cast<int>(m);
            if (i == 0 && m == 0) ser.label = style.label;
            if (!t.held(from) || !t.held(from + 1)) {
                if (i == 0 && m == 0) ctx.pieces.push_back(std::move(ser));
                continue;
            }
            const std::size_t to = std::min(piece_start(a, t, m + 1), t.last());
            ser.points.reserve(to - from + 1);
            for (std::size_t smp = from; smp <= to; ++smp)
                ser.points.push_back({t.q(i, smp), t.v(i, smp)});
            ctx.pieces.push_back(std::move(ser));
        }
    }
}

/// The springs' parameter that the panel maps to colours (color_by), with its range.
struct ColorByValues {
    const std::vector<double>* values = nullptr;  ///< null without color_by
    double lo = 0, hi = 0;

    /// Spring i's place on the colour map, in [0, 1]: 0.5 when every spring has one value.
    double at(std::size_t i) const { return hi > lo ? ((*values)[i] - lo) / (hi - lo) : 0.5; }
};

/// The panel's color_by values of the springs of `ctx.start` (none without color_by).
ColorByValues color_by_values(const PhaseContext& ctx) {
    if (ctx.in.spec.color_by == scene::ColorBy::none) return {};
    const std::vector<double>& v = parameter_values(ctx.start, ctx.in.spec.color_by);
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    return {&v, *lo, *hi};
}

/// The colour of spring i: its parameter on the colour map when the panel maps one (then drawn
/// opaque, so that the map's colours stay true), the run's otherwise.
plot::Color spring_color(const PhaseContext& ctx, const ColorByValues& by, std::size_t i,
                         const OrbitStyle& style) {
    if (!by.values) return style.line_color(ctx);
    return plot::map_color(ctx.theme, by.at(i));
}

/// Whole orbits, or their trails: a trail fades linearly to the panel over `trail` simulated
/// seconds. Lines, markers at the samples, or both, as the panel's `draw` says.
void add_whole_orbits(plot::Panel& p, const PhaseContext& ctx, const Samples& t,
                      std::size_t springs, const OrbitStyle& style) {
    const double now = t.t(t.last());
    const double trail = ctx.animation && ctx.animation->trail ? *ctx.animation->trail : 0;
    // an animation draws lines: its frames may no longer hold the older samples
    const DrawMode mode = ctx.animation ? DrawMode{}
                                        : draw_mode(ctx.in.spec, fastest_omega(ctx.start),
                                                    t.dt() * static_cast<double>(t.every()));
    const float marker_size = ctx.many() ? std::clamp(style.width * 2.5f, 3.0f, 7.0f) : 10.0f;
    const ColorByValues by = color_by_values(ctx);
    for (std::size_t i = 0; i < springs; ++i) {
        const plot::Color col = spring_color(ctx, by, i, style);
        if (mode.markers) {
            std::vector<dvec2> pts;
            pts.reserve(t.samples());
            for (std::size_t smp = 0; smp < t.samples(); ++smp)
                pts.push_back({t.q(i, smp), t.v(i, smp)});
            p.markers.push_back(iterate_markers(std::move(pts), col, marker_size,
                                                i == 0 && !mode.lines ? style.label : ""));
        }
        if (!mode.lines) continue;
        plot::Series ser;
        ser.points.reserve(t.samples());
        for (std::size_t smp = 0; smp < t.samples(); ++smp) {
            if (trail > 0) {
                const double age = now - t.t(smp);
                if (age > trail && smp + 1 < t.samples() && now - t.t(smp + 1) > trail) continue;
                const float fade = static_cast<float>(std::clamp(1.0 - age / trail, 0.0, 1.0));
                ser.colors.push_back(blend_over(style.color, style.alpha * fade, ctx.theme));
            }
            ser.points.push_back({t.q(i, smp), t.v(i, smp)});
        }
        ser.color = col;
        ser.width = mode.markers ? std::max(1.0f, style.width * 0.5f) : style.width;
        if (i == 0) ser.label = style.label;
        p.series.push_back(std::move(ser));
    }
}

/// An animation's markers at every spring's current state.
void add_current_markers(plot::Panel& p, const PhaseContext& ctx, const Samples& t,
                         plot::Color col) {
    plot::Markers now_at;
    for (std::size_t i = 0; i < ctx.n(); ++i) {
        const dvec2 q{t.q(i, t.last()), t.v(i, t.last())};
        if (std::isfinite(q.x) && std::isfinite(q.y)) now_at.points.push_back(q);
    }
    const float size = ctx.many() ? 7.0f : 15.0f;
    now_at.style = {render::MarkerShape::disc, size, col, ctx.theme.text, ctx.many() ? 0.0f : 2.0f};
    p.markers.push_back(std::move(now_at));
}

/// The exact orbit of each spring, dashed, under everything else.
void add_exact_orbits(plot::Panel& p, PhaseContext& ctx, const Samples& t) {
    for (std::size_t i = 0; i < ctx.n(); ++i) {
        plot::Series ex;
        ex.points = analysis::exact_orbit(ctx.start.m[i], ctx.start.k[i], ctx.start.c[i],
                                          {t.q(i, 0), t.v(i, 0)}, ctx.duration);
        ex.color = ctx.theme.text;
        ex.width = 2;
        ex.dash = 10, ex.gap = 8;
        if (!ctx.exact_labelled) ex.label = "exact", ctx.exact_labelled = true;
        p.series.insert(p.series.begin(), std::move(ex));
    }
}

/// Whether the modified energy `form` is positive in every direction of the phase plane, so
/// that its level sets are ellipses (symplectic Euler: omega dt < 2; beyond, hyperbolas).
bool definite(sim::ModifiedEnergy form, double m, double k, double dt) {
    const double w = std::sqrt(k / m);
    for (int j = 0; j < 64; ++j) {
        const double a = 2 * std::numbers::pi * j / 64;
        if (!(analysis::modified_energy(form, m, k, dt, std::cos(a), w * std::sin(a)) > 0))
            return false;
    }
    return true;
}

/// The level set of the modified energy `form` through each spring's start, dashed.
void add_conserved_ellipses(plot::Panel& p, PhaseContext& ctx, const Samples& t,
                            sim::ModifiedEnergy form, double dt, plot::Color col) {
    for (std::size_t i = 0; i < ctx.n(); ++i) {
        plot::Series el;
        el.points = analysis::modified_energy_ellipse(form, ctx.start.m[i], ctx.start.k[i], dt,
                                                      {t.q(i, 0), t.v(i, 0)});
        if (el.points.size() < 2 || !definite(form, ctx.start.m[i], ctx.start.k[i], dt))
            continue;  // no ellipse: past the scheme's stability limit
        el.color = plot::with_alpha(col, 0.9f);
        el.width = 2;
        el.dash = 4, el.gap = 6;
        if (!ctx.ellipse_labelled) el.label = "conserved ellipse", ctx.ellipse_labelled = true;
        p.series.push_back(std::move(el));
    }
}

/// Hollow markers at the starts, filled ones at the ends.
void add_start_end(plot::Panel& p, const PhaseContext& ctx, const Samples& t, plot::Color col) {
    plot::Markers a, b;
    for (std::size_t i = 0; i < ctx.n(); ++i) {
        a.points.push_back({t.q(i, 0), t.v(i, 0)});
        b.points.push_back({t.q(i, t.last()), t.v(i, t.last())});
    }
    const plot::Theme& theme = ctx.theme;
    a.style = {render::MarkerShape::disc, 13, theme.panel.a > 0 ? theme.panel : theme.background,
               theme.text, 2.5f};
    b.style = {render::MarkerShape::disc, 13, col, theme.text, 1.5f};
    p.markers.push_back(std::move(a));
    p.markers.push_back(std::move(b));
}

/// The colour levels of the final-state dots: springs of one level share one Markers.
constexpr int kFinalStateLevels = 64;
/// The most final-state dots a run shows: every k-th spring beyond it, so that the dots stay
/// apart enough to show their colours.
constexpr std::size_t kMaxFinalStates = 120;

/// A dot at the last state of every spring (every k-th of more than kMaxFinalStates, the first
/// and last included), in the spring's orbit colour (with color_by, the map's colour of its
/// level out of kFinalStateLevels) ringed in the text colour, over the orbits:
/// springs that started together and drift apart in phase show as a spread-out chain.
void add_final_states(plot::Panel& p, const PhaseContext& ctx, const Samples& t,
                      const OrbitStyle& style) {
    const std::size_t n = ctx.n();
    const std::size_t every = (n + kMaxFinalStates - 1) / kMaxFinalStates;
    const ColorByValues by = color_by_values(ctx);
    std::vector<plot::Markers> levels(by.values ? static_cast<std::size_t>(kFinalStateLevels) : 1);
    for (std::size_t i = 0; i < n; ++i) {
        if (i % every != 0 && i + 1 != n) continue;
        const std::size_t level =
            by.values ? static_cast<std::size_t>(std::lround(by.at(i) * (kFinalStateLevels - 1)))
                      : 0;
        levels[level].points.push_back({t.q(i, t.last()), t.v(i, t.last())});
    }
    bool labelled = false;
    for (std::size_t l = 0; l < levels.size(); ++l) {
        plot::Markers& mk = levels[l];
        if (mk.points.empty()) continue;
        const plot::Color fill =
            by.values ? plot::map_color(ctx.theme, static_cast<double>(l) / (kFinalStateLevels - 1))
                      : style.color;
        mk.style = {render::MarkerShape::disc, 12, fill, ctx.theme.text, 1.5f};
        if (!labelled) {
            char buf[64];
            std::snprintf(buf, sizeof buf, "state at t = %g s", t.t(t.last()));
            mk.label = buf;
            labelled = true;
        }
        p.markers.push_back(std::move(mk));
    }
}

/// Six short arrows along each orbit's direction, 4% of the window long, up to its first
/// non-finite sample.
void add_direction_arrows(plot::Panel& p, const PhaseContext& ctx, const Samples& t,
                          plot::Color col) {
    const std::size_t per = std::max<std::size_t>(1, t.samples() / 6);
    for (std::size_t i = 0; i < ctx.n(); ++i)
        for (std::size_t smp = per / 2; smp + 1 < t.samples(); smp += per) {
            const dvec2 a{t.q(i, smp), t.v(i, smp)}, b{t.q(i, smp + 1), t.v(i, smp + 1)};
            if (!std::isfinite(b.x) || !std::isfinite(b.y)) break;
            const dvec2 d = b - a;
            const double qs = p.x.limits->second - p.x.limits->first;
            const double vs = p.y.limits->second - p.y.limits->first;
            const double len = std::hypot(d.x / qs, d.y / vs);
            if (len <= 0) continue;
            p.arrows.push_back({a, a + d * (0.04 / len), col, 2.5f, 16});
        }
}

/// A note when an orbit leaves the automatic window.
void note_off_window(plot::Panel& p, const PhaseContext& ctx, const Samples& t, plot::Color col) {
    double worst = 0;
    for (std::size_t i = 0; i < ctx.n(); ++i) worst = std::max(worst, t.max_abs_q(i));
    if (ctx.in.spec.x_limits || worst <= p.x.limits->second) return;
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

/// One run's orbits and overlays, in drawing order.
void add_run(plot::Panel& p, PhaseContext& ctx, const std::string& sc, double dt,
             const sim::BatchRun& run) {
    const scene::Panel& spec = ctx.in.spec;
    const Samples t(run);
    const OrbitStyle style = orbit_style(ctx, sc, dt);
    const plot::Color col = style.color;
    const bool area = has(spec, Overlay::area);
    if (area && ctx.n() >= 3)
        add_area_overlay(p, t, ctx.n(), *run.spec.scheme, dt, ctx.start, col, ctx.theme);
    const std::size_t orbit_springs = area ? 0 : ctx.n();
    if (grows_in_pieces(ctx.animation, t))
        add_orbit_pieces(ctx, t, orbit_springs, style);
    else
        add_whole_orbits(p, ctx, t, orbit_springs, style);
    if (ctx.animation && ctx.animation->markers && ctx.n() <= kMaxCurrentMarkers)
        add_current_markers(p, ctx, t, col);
    // the exact orbits and modified ellipses are the linear model's
    const bool linear = !ctx.start.general_force();
    if (linear && has(spec, Overlay::exact) && ctx.per_spring_overlays())
        add_exact_orbits(p, ctx, t);
    const sim::ModifiedEnergy form = run.spec.scheme->info().modified_energy;
    if (linear && has(spec, Overlay::modified_ellipse) && form != sim::ModifiedEnergy::none &&
        ctx.per_spring_overlays())
        add_conserved_ellipses(p, ctx, t, form, dt, col);
    if (has(spec, Overlay::start_end) && ctx.per_spring_overlays()) add_start_end(p, ctx, t, col);
    if (has(spec, Overlay::final_states) && !ctx.animation) add_final_states(p, ctx, t, style);
    if (has(spec, Overlay::arrows) && ctx.per_spring_overlays() && t.samples() > 8)
        add_direction_arrows(p, ctx, t, col);
    note_off_window(p, ctx, t, col);
    if (has(spec, Overlay::divergence)) note_divergence(p, sc, run, 0.97, text::HAlign::right, col);
}

/// draw = "density": the runs' current states (their last samples) binned per pixel, or with
/// density = "time" every sample up to the last (each spring's orbit integrated over the
/// samples), with the area overlay's hulls and note and the divergence note; no orbits.
void add_density(plot::Panel& p, const PhaseContext& ctx, const std::vector<sim::BatchRun>& runs) {
    const scene::Panel& spec = ctx.in.spec;
    plot::Density d;
    d.log = spec.density_log;
    for (const auto& sc : ctx.in.schemes)
        for (double dt : ctx.in.dts)
            if (const sim::BatchRun* run = find_run(runs, sc, dt)) {
                const Samples t(*run);
                // a streamed run's counts are binned while it steps (DensityStream::put_counts)
                const std::size_t from = spec.density_time ? 0 : t.last();
                if (!run->initial) {
                    d.points.reserve(d.points.size() + ctx.n() * (t.last() - from + 1));
                    for (std::size_t s = from; s <= t.last(); ++s)
                        for (std::size_t i = 0; i < ctx.n(); ++i)
                            d.points.push_back({t.q(i, s), t.v(i, s)});
                }
                const plot::Color col = orbit_style(ctx, sc, dt).color;
                if (has(spec, Overlay::area) && ctx.n() >= 3)
                    add_area_overlay(p, t, ctx.n(), *run->spec.scheme, dt, ctx.start, col,
                                     ctx.theme);
                if (has(spec, Overlay::divergence))
                    note_divergence(p, sc, *run, 0.97, text::HAlign::right, col);
            }
    p.density = std::move(d);
    p.color_bar = plot::ColorBar{
        0, 1, spec.density_time ? "samples per pixel" : "springs per pixel", spec.density_log};
}

}  // namespace

plot::Panel phase_panel(const PanelInstance& in, const std::vector<sim::BatchRun>& runs,
                        const plot::Theme& theme, const scene::Animation* animation,
                        int* finished) {
    const scene::Panel& spec = in.spec;
    plot::Panel p = titled_panel(in, "position q [m]", "velocity \\dot{q} [m/s]");
    const sim::BatchRun* first = first_run(in, runs);
    if (!first) return p;
    // the initial states are the trajectory's first sample (a streamed run keeps them whole)
    const Samples t0(*first);
    sim::Ensemble copied;
    if (!first->initial) {
        copied = first->final_state;
        for (std::size_t i = 0; i < copied.size(); ++i)
            copied.q[i] = t0.q(i, 0), copied.v[i] = t0.v(i, 0);
    }
    const sim::Ensemble& start = first->initial ? *first->initial : copied;
    // the window of the springs, where the scene does not fix both limits
    std::pair<std::pair<double, double>, std::pair<double, double>> window{{-1, 1}, {-1, 1}};
    if (!spec.x_limits || !spec.y_limits) {
        window = phase_window(start);
        // not in an animation: the window must not depend on the samples a frame still holds
        if (spec.window == scene::Window::orbits && !animation)
            window = orbits_window(in, runs, window);
    }
    const auto [window_q, window_v] = window;
    if (spec.color_by != scene::ColorBy::none) p.color_bar = parameter_bar(start, spec.color_by);
    p.x.limits = limits_or(spec.x_limits, window_q);
    p.y.limits = limits_or(spec.y_limits, window_v);
    p.x.exact = spec.x_limits.has_value(), p.y.exact = spec.y_limits.has_value();
    if (spec.equal_aspect) p.aspect = std::sqrt(start.k[0] / start.m[0]);
    if (spec.wrap_angle && !spec.x_limits) p.x.limits = {-std::numbers::pi, std::numbers::pi};
    // a time-dependent force's field is drawn at the frame's time: under an animated orbit it
    // moves with the drive (figure/pieces.cpp then redraws what lies under the orbits)
    const double field_t =
        underlay_time(spec, start, animation, static_cast<double>(t0.step(t0.last())) * t0.dt());
    if (has(spec, Overlay::flow_field)) {
        if (start.general_force())
            add_general_flow_field(p, start, theme, field_t);
        else
            add_flow_field(p, start, theme);
    }
    if (has(spec, Overlay::energy_sketch)) add_energy_sketch(p, start, theme);
    add_portrait_underlays(p, spec, start, theme, field_t);
    // a still of a force that depends on t shows its field at one time: say which
    if (animation == nullptr && field_moves_with_t(spec, start)) {
        plot::Note at_t0;
        at_t0.text = "field at t = 0 (the force depends on t)";
        at_t0.at = {0.97, 0.97};
        at_t0.halign = text::HAlign::right;
        at_t0.valign = text::VAlign::bottom;
        at_t0.color = theme.muted;
        p.notes.push_back(std::move(at_t0));
    }
    PhaseContext ctx{.in = in,
                     .theme = theme,
                     .animation = animation,
                     .start = start,
                     .duration = static_cast<double>(t0.step(t0.last())) * t0.dt(),
                     .finished = finished,
                     .pieces = {}};
    if (spec.draw == scene::Draw::density) {
        add_density(p, ctx, runs);
    } else {
        for (const auto& sc : in.schemes)
            for (double dt : in.dts)
                if (const sim::BatchRun* run = find_run(runs, sc, dt))
                    add_run(p, ctx, sc, dt, *run);
        for (plot::Series& ser : ctx.pieces) p.series.push_back(std::move(ser));
    }
    add_portrait_overlays(p, spec, start, ctx.duration, theme);
    if (spec.wrap_angle) wrap_panel_angles(p);
    return p;
}

}  // namespace phasespace::figure

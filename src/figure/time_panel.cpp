#include "figure/time_panel.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "analysis/energy.h"
#include "analysis/exact.h"
#include "analysis/force_analysis.h"
#include "analysis/invariants.h"
#include "figure/pieces.h"
#include "figure/samples.h"
#include "figure/schemes.h"

namespace phasespace::figure {
namespace {

/// What a time panel plots of one spring: E / E_0 or q, at a sample or of a state.
struct Quantity {
    bool energy;
    double m, k, e0;
    /// a general force law's ensemble and spring: its energy m v^2/2 + V(q) instead
    const sim::Ensemble* general = nullptr;
    std::size_t spring = 0;

    double of(double q, double v) const {
        if (!energy) return q;
        if (general != nullptr) {
            return analysis::spring_energy(*general, spring, q, v).value_or(std::nan("")) / e0;
        }
        return analysis::energy(m, k, q, v) / e0;
    }
};

/// A curve that only grows under fixed axes, in pieces that later frames keep, as the phase
/// panels' orbits (the first keeps the legend entry; the others whose samples were dropped are
/// in the frames' layer already).
void add_curve_pieces(std::vector<plot::Series>& pieces, const scene::Animation& a,
                      const Samples& t, std::size_t spring, const Quantity& y,
                      const plot::Series& style) {
    for (std::int64_t mp = 0;; ++mp) {
        const std::size_t from = piece_start(a, t, mp);
        if (from + 1 >= t.samples()) break;
        plot::Series piece;
        piece.color = style.color, piece.width = style.width;
        piece.chunk = static_cast<int>(mp);
        if (mp == 0 && spring == 0) piece.label = style.label;
        if (t.held(from) && t.held(from + 1)) {
            const std::size_t to = std::min(piece_start(a, t, mp + 1), t.last());
            piece.points.reserve(to - from + 1);
            for (std::size_t smp = from; smp <= to; ++smp)
                piece.points.push_back({t.t(smp), y.of(t.q(spring, smp), t.v(spring, smp))});
        } else if (mp != 0 || spring != 0) {
            continue;
        }
        pieces.push_back(std::move(piece));
    }
}

/// The exact curve of a spring over the run, dashed, under everything else.
plot::Series exact_curve(const Samples& t, std::size_t spring, double c, const Quantity& y,
                         const plot::Theme& theme) {
    plot::Series ex;
    const double duration = t.t(t.last());
    for (int i = 0; i <= 2000; ++i) {
        const double tt = duration * i / 2000;
        const auto s = analysis::exact_state(y.m, y.k, c, {t.q(spring, 0), t.v(spring, 0)}, tt);
        ex.points.push_back({tt, y.of(s.q, s.v)});
    }
    ex.color = theme.text;
    ex.width = 2;
    ex.dash = 10, ex.gap = 8;
    if (spring == 0) ex.label = "exact";
    return ex;
}

/// The scheme's conserved modified energy of spring 0 over its own start value, dashed in the
/// scheme's colour: flat where the scheme conserves it.
plot::Series modified_energy_curve(const Samples& t, sim::ModifiedEnergy form, double m, double k,
                                   double dt, const std::string& scheme, const plot::Theme& theme) {
    plot::Series ser;
    const double h0 = analysis::modified_energy(form, m, k, dt, t.q(0, 0), t.v(0, 0));
    ser.points.reserve(t.samples());
    for (std::size_t smp = 0; smp < t.samples(); ++smp)
        ser.points.push_back(
            {t.t(smp), analysis::modified_energy(form, m, k, dt, t.q(0, smp), t.v(0, smp)) / h0});
    ser.color = theme.text;
    ser.width = 2;
    ser.dash = 6, ser.gap = 5;
    ser.label = scheme_title(scheme) + ": modified energy";
    return ser;
}

/// Axis limits the scene does not fix: the whole run in time, and an energy window clipped at
/// 3 E_0 so that a diverging energy does not squash the others.
void automatic_limits(plot::Panel& p, bool energy, double t_end) {
    if (!p.x.limits && t_end > 0) p.x.limits = std::pair{0.0, t_end};
    if (energy && !p.y.limits && !p.y.log) {
        double hi = 1.05;
        for (const auto& ser : p.series)
            for (const auto& pt : ser.points)
                if (std::isfinite(pt.y)) hi = std::max(hi, std::min(pt.y, 3.0));
        p.y.limits = std::pair{0.0, hi * 1.05};
    }
}

}  // namespace

plot::Panel time_panel(const PanelInstance& in, const std::vector<sim::BatchRun>& runs,
                       const plot::Theme& theme, bool energy, const scene::Animation* animation,
                       int* finished) {
    const scene::Panel& spec = in.spec;
    plot::Panel p = titled_panel(in, "time t [s]", energy ? "energy E / E_0" : "position q [m]");
    p.y.log = energy && spec.log_y;
    p.legend_corner = plot::Corner::top_left;
    if (spec.x_limits) p.x.limits = std::pair{(*spec.x_limits)[0], (*spec.x_limits)[1]};
    if (spec.y_limits) p.y.limits = std::pair{(*spec.y_limits)[0], (*spec.y_limits)[1]};
    bool exact_done = false;
    double t_end = 0;
    std::vector<plot::Series> pieces;  ///< the growing curves' pieces, drawn after the rest
    /// the modified energies, dashed over every scheme's curve: RK4's energy lies on 1 too
    std::vector<plot::Series> on_top;
    for (const auto& sc : in.schemes) {
        for (double dt : in.dts) {
            const sim::BatchRun* run = find_run(runs, sc, dt);
            if (!run) continue;
            const Samples t(*run);
            const auto& e = run->final_state;
            const std::size_t n = e.size();
            const plot::Color col = scheme_color(sc, theme);
            // an animation draws lines: its frames may no longer hold the older samples
            const DrawMode mode = animation ? DrawMode{}
                                            : draw_mode(spec, fastest_omega(e),
                                                        t.dt() * static_cast<double>(t.every()));
            t_end = std::max(t_end, t.t(t.last()));
            // every spring of the ensemble, thinner when there are many; the legend says how many
            const std::string label =
                run_label(in, sc, dt) +
                (n > 1 ? " (all " + std::to_string(n) + " springs)" : std::string());
            if (energy && e.general_force() && !e.force->conservative()) {
                if (p.notes.empty()) {
                    // f depends on v or t (ForceLaw::conservative)
                    p.notes.push_back({"no conserved energy",
                                       {0.03, 0.5},
                                       false,
                                       text::HAlign::left,
                                       text::VAlign::middle,
                                       std::nullopt,
                                       0});
                }
                continue;
            }
            for (std::size_t i = 0; i < n; ++i) {
                const double m = e.m[i], k = e.k[i];
                Quantity y{energy, m, k, analysis::energy(m, k, t.q(i, 0), t.v(i, 0))};
                if (e.general_force()) {
                    y.general = &e;
                    y.spring = i;
                    y.e0 = analysis::spring_energy(e, i, t.q(i, 0), t.v(i, 0)).value_or(1);
                }
                plot::Series ser;
                ser.color = col;
                ser.width = n > 1 ? std::clamp(6.0f / std::sqrt(static_cast<float>(n)), 0.6f,
                                               theme.line_width)
                                  : theme.line_width;
                if (i == 0) ser.label = label;
                if (time_panel_grows(spec, animation, t)) {
                    *finished = std::min(*finished, finished_pieces(*animation, t));
                    add_curve_pieces(pieces, *animation, t, i, y, ser);
                    continue;
                }
                std::vector<glm::dvec2> pts;
                pts.reserve(t.samples());
                for (std::size_t smp = 0; smp < t.samples(); ++smp)
                    pts.push_back({t.t(smp), y.of(t.q(i, smp), t.v(i, smp))});
                if (mode.markers) {
                    p.markers.push_back(iterate_markers(pts, col, n > 1 ? 4.0f : 9.0f,
                                                        i == 0 && !mode.lines ? label : ""));
                }
                if (mode.lines) {
                    if (mode.markers) ser.width = std::max(1.0f, ser.width * 0.5f);
                    ser.points = std::move(pts);
                    p.series.push_back(std::move(ser));
                }
                const sim::ModifiedEnergy form = run->spec.scheme->info().modified_energy;
                if (energy && i == 0 && !animation && form != sim::ModifiedEnergy::none &&
                    !e.general_force() && has(spec, scene::Overlay::modified_ellipse))
                    on_top.push_back(modified_energy_curve(t, form, m, k, dt, sc, theme));
                if (has(spec, scene::Overlay::exact) && !exact_done && i < kMaxExactOrbits &&
                    !e.general_force()) {
                    p.series.insert(p.series.begin(), exact_curve(t, i, e.c[i], y, theme));
                    if (i + 1 == std::min(n, kMaxExactOrbits)) exact_done = true;
                }
            }
            if (has(spec, scene::Overlay::divergence))
                note_divergence(p, sc, *run, 0.03, text::HAlign::left, col);
        }
    }
    for (plot::Series& line : on_top) p.series.push_back(std::move(line));
    for (plot::Series& piece : pieces) p.series.push_back(std::move(piece));
    automatic_limits(p, energy, t_end);
    return p;
}

}  // namespace phasespace::figure

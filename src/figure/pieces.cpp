#include "figure/pieces.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "figure/panel.h"
#include "figure/portrait.h"

namespace phasespace::figure {
namespace {

/// What the frames after the current one read, gathered panel by panel.
struct Needs {
    std::vector<std::size_t> from;  ///< per run: the first sample read after sample 0
    std::vector<bool> shown;        ///< per run: whether a panel draws it
    bool under_changes = false;     ///< what is drawn under the growing pieces changes
    bool grows = false;             ///< some curve grows in pieces

    void read(std::size_t r, std::size_t first) {
        from[r] = shown[r] ? std::min(from[r], first) : first;
        shown[r] = true;
    }
};

/// The first sample a layer of `layer_pieces` finished pieces leaves to be read (< 0: no layer).
std::size_t after_layer(const scene::Animation& a, const Samples& t, int layer_pieces) {
    return layer_pieces < 0 ? 0 : std::min(t.samples() - 1, piece_start(a, t, layer_pieces));
}

/// A time panel's reads: the first spring's curve, in pieces when nothing under it changes.
/// False when a curve reads the whole history.
bool time_panel_needs(const PanelInstance& in, const std::vector<sim::BatchRun>& runs,
                      const scene::Animation& a, int layer_pieces, Needs& needs) {
    for (const auto& sc : in.schemes)
        for (double dt : in.dts) {
            const sim::BatchRun* run = find_run(runs, sc, dt);
            if (!run) continue;
            const Samples t(*run);
            if (!time_panel_grows(in.spec, &a, t)) return false;
            needs.grows = true;
            needs.read(static_cast<std::size_t>(run - runs.data()),
                       after_layer(a, t, layer_pieces));
        }
    return true;
}

/// Whether the exact orbits drawn under a phase panel's curves change from frame to frame: one
/// spans a period when undamped, else the whole run so far.
bool exact_orbit_changes(const sim::Ensemble& e, double duration) {
    for (std::size_t i = 0; i < e.size(); ++i)
        if (e.c[i] != 0 || duration < 2 * std::numbers::pi / std::sqrt(e.k[i] / e.m[i]))
            return true;
    return false;
}

/// The first sample a phase panel's orbit of a run reads in the frames to come.
std::size_t orbit_needs_from(const scene::Animation& a, const Samples& t, int layer_pieces,
                             Needs& needs) {
    const double trail = a.trail ? *a.trail : 0;
    if (grows_in_pieces(&a, t)) {
        needs.grows = true;
        return after_layer(a, t, layer_pieces);
    }
    if (trail > 0) {
        // a trail skips the samples whose successor is older than `trail`
        const double now = t.t(t.samples() - 1);
        std::size_t k = t.samples() - 1;
        while (k > 0 && t.held(k - 1) && now - t.t(k) <= trail) --k;
        return k;
    }
    return 0;  // the whole orbit
}

/// A phase panel's reads. False when a curve reads the whole history (direction arrows).
bool phase_panel_needs(const PanelInstance& in, const std::vector<sim::BatchRun>& runs,
                       const scene::Animation& a, int layer_pieces, Needs& needs) {
    const scene::Panel& spec = in.spec;
    const sim::BatchRun* first = first_run(in, runs);
    if (!first) return true;
    const Samples t0(*first);
    const double duration = t0.t(t0.samples() - 1);
    for (const auto& sc : in.schemes) {
        for (double dt : in.dts) {
            const sim::BatchRun* run = find_run(runs, sc, dt);
            if (!run) continue;
            const Samples t(*run);
            const sim::Ensemble& e = run->final_state;
            const std::size_t n = e.size();
            if (has(spec, scene::Overlay::arrows) && n <= kMaxExactOrbits) return false;
            // a time-integrated density bins every sample so far
            if (spec.draw == scene::Draw::density && spec.density_time) return false;
            if (has(spec, scene::Overlay::area) && n >= 3) needs.under_changes = true;
            if (field_moves_with_t(spec, e)) needs.under_changes = true;
            if (has(spec, scene::Overlay::exact) && n <= kMaxExactOrbits &&
                exact_orbit_changes(e, duration))
                needs.under_changes = true;
            std::size_t from = t.samples() - 1;  // markers, start and end, area: the last
            if (!has(spec, scene::Overlay::area) && n > 0)
                from = std::min(from, orbit_needs_from(a, t, layer_pieces, needs));
            needs.read(static_cast<std::size_t>(run - runs.data()), from);
        }
    }
    return true;
}

}  // namespace

std::size_t piece_start(const scene::Animation& a, const Samples& t, std::int64_t m) {
    const double time = static_cast<double>(m * kFramesPerPiece) / a.fps * a.time_scale;
    return static_cast<std::size_t>(std::llround(time / t.dt()) / t.every());
}

int finished_pieces(const scene::Animation& a, const Samples& t) {
    const auto last = static_cast<std::size_t>(t.step(t.samples() - 1) / t.every());
    int m = 0;
    while (piece_start(a, t, m + 1) <= last && piece_start(a, t, m + 1) > piece_start(a, t, m)) ++m;
    return m;
}

bool grows_in_pieces(const scene::Animation* a, const Samples& t) {
    return a != nullptr && !(a->trail && *a->trail > 0) &&
           static_cast<double>(kFramesPerPiece) / a->fps * a->time_scale >=
               2 * t.dt() * static_cast<double>(t.every());
}

bool time_panel_grows(const scene::Panel& spec, const scene::Animation* a, const Samples& t) {
    return grows_in_pieces(a, t) && spec.x_limits && spec.y_limits &&
           !has(spec, scene::Overlay::exact);
}

std::vector<std::size_t> samples_needed_from(const scene::Scene& s,
                                             const std::vector<sim::BatchRun>& runs,
                                             int layer_pieces) {
    const std::vector<std::size_t> any(runs.size(), 0);
    if (!s.animation) return any;
    const scene::Animation& a = *s.animation;
    Needs needs;
    // runs no panel shows: the running label reads their last sample
    for (const sim::BatchRun& r : runs) needs.from.push_back(Samples(r).samples() - 1);
    needs.shown.assign(runs.size(), false);
    for (const PanelInstance& in : expand_panels(s)) {
        const scene::PanelKind kind = in.spec.kind;
        const bool ok = kind == scene::PanelKind::energy || kind == scene::PanelKind::position
                            ? time_panel_needs(in, runs, a, layer_pieces, needs)
                            : kind != scene::PanelKind::phase ||
                                  phase_panel_needs(in, runs, a, layer_pieces, needs);
        if (!ok) return any;
    }
    if (needs.grows && needs.under_changes) return any;
    return needs.from;
}

}  // namespace phasespace::figure

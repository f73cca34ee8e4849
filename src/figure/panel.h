#pragma once
// What the panel builders share: a scene panel expanded to the panels it draws, the runs each
// one shows, and the labels and notes every panel kind writes the same way.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "plot/figure.h"
#include "scene/scene.h"
#include "sim/run.h"

namespace phasespace::figure {

/// The most springs a phase panel draws overlays of, one per spring (exact orbits, conserved
/// ellipses, start and end markers, direction arrows): more would hide the orbits.
inline constexpr std::size_t kMaxExactOrbits = 8;

/// One panel to draw: a scene panel with its scheme and dt subsets fixed.
struct PanelInstance {
    scene::Panel spec;
    std::vector<std::string> schemes;
    std::vector<double> dts;
    std::string title;
};

/// The panels the scene draws, in order: each [[panel]] repeated per scheme and/or dt as its
/// `repeat` says; a scene without panels draws one phase panel per scheme.
std::vector<PanelInstance> expand_panels(const scene::Scene& scene);

/// A panel with the instance's title and legend switch, and axis labels: the scene's, or the
/// panel kind's `x_label` and `y_label`.
plot::Panel titled_panel(const PanelInstance& in, const std::string& x_label,
                         const std::string& y_label);

/// Whether the panel draws overlay `o`.
bool has(const scene::Panel& panel, scene::Overlay o);

/// The run of `scheme` at `dt`, or nullptr.
const sim::BatchRun* find_run(const std::vector<sim::BatchRun>& runs, const std::string& scheme,
                              double dt);

/// The first of the panel's runs (schemes outer, dt inner) that `runs` holds, or nullptr.
const sim::BatchRun* first_run(const PanelInstance& in, const std::vector<sim::BatchRun>& runs);

/// A time step as titles and labels print it.
std::string dt_text(double dt);

/// The legend label of a run: the scheme's title, with its dt when the panel shows several.
std::string run_label(const PanelInstance& in, const std::string& scheme, double dt);

/// The panel's fixed limits `limits`, or `fallback` when there are none.
std::pair<double, double> limits_or(const std::optional<std::array<double, 2>>& limits,
                                    std::pair<double, double> fallback);

/// Whether a panel joins a run's samples by lines, marks them, or both.
struct DrawMode {
    bool lines = true, markers = false;
};

/// The panel's `draw`; "auto" marks the samples (and draws no lines) when a period of the
/// fastest spring (angular frequency `omega` [1/s]) spans fewer than
/// scene::kMarkersBelowSamplesPerPeriod samples `sample_dt` [s] apart.
DrawMode draw_mode(const scene::Panel& spec, double omega, double sample_dt);

/// The largest sqrt(k/m) of the ensemble [1/s].
double fastest_omega(const sim::Ensemble& e);

/// Markers at the samples `points`, in `color`, `size` px wide (the iterates of a run).
plot::Markers iterate_markers(std::vector<glm::dvec2> points, plot::Color color, float size,
                              std::string label);

/// When `run` diverged: a note "<title> diverged at t = ..." at x (a window fraction), stacked
/// upwards from the bottom under the panel's earlier notes.
void note_divergence(plot::Panel& p, const std::string& scheme, const sim::BatchRun& run, double x,
                     text::HAlign halign, plot::Color color);

}  // namespace phasespace::figure

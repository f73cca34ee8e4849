#pragma once
// Wires a scene to a figure: runs the scene's simulations and turns trajectories, exact
// solutions, step matrices and convergence studies into plot panels.

#include <csignal>
#include <string>
#include <vector>

#include "core/stop.h"
#include "plot/figure.h"
#include "scene/scene.h"
#include "sim/run.h"

namespace phasespace::figure {

/// The plot theme the scene's figure.theme names.
plot::Theme scene_theme(const scene::Scene& scene);

/// The runs of a scene: every scheme of sim.schemes at every sim.dt, on the scene's ensemble;
/// recorded every sim.every steps, or every step when `every_step` is set (for runs_until).
/// When `stop` becomes non-zero the runs end early (see sim::RunParams::stop) and are garbage.
std::vector<sim::BatchRun> simulate_scene(const scene::Scene& scene, bool every_step = false,
                                          core::StopToken stop = {});

/// Copies of `every_step` (runs recorded at every step) cut at simulated time `t` [s]: a run at
/// time step dt keeps its first round(t / dt) steps (at most all), recorded every sim.every
/// steps and at the last, as if the scene had been run with sim.duration = t.
std::vector<sim::BatchRun> runs_until(const scene::Scene& scene,
                                      const std::vector<sim::BatchRun>& every_step, double t);

/// What one drawn panel shows (for tests and captions).
struct PanelContent {
    scene::PanelKind kind = scene::PanelKind::phase;
    std::vector<std::string> schemes;
    std::vector<double> dts;
};

struct SceneFigure {
    plot::Figure figure;
    std::vector<PanelContent> contents;  ///< one per figure.panels entry
    /// In an animation: the pieces of the growing orbits (plot::Series::chunk) below this
    /// index are finished, the same in every later frame.
    int finished_pieces = 1 << 30;
};

/// For an animation drawn frame by frame, with the finished pieces [0, layer_pieces) of its
/// growing curves kept in a layer (layer_pieces < 0: no layer): per run of `runs` (the cut of
/// the frame just drawn), the first sample that a later frame can read. Sample 0 and the
/// samples from there on are read; 0 says any may be: arrows, whole orbits and time panels
/// with an exact curve or automatic limits draw the whole history, and a layer is redrawn
/// from every piece while what is drawn under the pieces still changes (area fills, the exact
/// orbit in its first period or damped).
std::vector<std::size_t> samples_needed_from(const scene::Scene& scene,
                                             const std::vector<sim::BatchRun>& runs,
                                             int layer_pieces);

/// Builds the figure of `scene` from its runs (as simulate_scene returns them).
SceneFigure build_scene_figure(const scene::Scene& scene, const std::vector<sim::BatchRun>& runs);

/// The exact orbit's half-widths (q amplitude, v amplitude) of a spring started at (q0, v0).
std::pair<double, double> exact_amplitudes(double m, double k, double q0, double v0);

/// Convex hull (counter-clockwise) and its area: the phase area of an ensemble.
std::vector<glm::dvec2> convex_hull(std::vector<glm::dvec2> points);
double polygon_area(const std::vector<glm::dvec2>& polygon);

}  // namespace phasespace::figure

#pragma once
// figure/: from a scene to a plot. It owns the expansion of a scene into runs (runs.h, the one
// place that does it for render, animate, golden and interactive), the scene's panels as plot
// panels, one file per kind (phase_panel, time_panel, stability_panel, convergence_panel, with
// the area overlay in area.h), how a scheme looks (schemes.h), an animation's growing curves
// in pieces (pieces.h), and the scene's image through one canvas (render.h). The mathematics
// it draws is analysis's; it may use core, sim, analysis, toml, scene, io, text, render and
// plot, never animation or what comes after.

#include <string>
#include <vector>

#include "figure/pieces.h"
#include "figure/runs.h"
#include "plot/figure.h"
#include "scene/scene.h"
#include "sim/run.h"

namespace phasespace::figure {

/// The plot theme the scene's figure.theme names.
plot::Theme scene_theme(const scene::Scene& scene);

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

/// The time an animation frame of `runs` shows: the time their cut was asked for
/// (sim::BatchRun::cut_time), else the last sample's time [s]. (A still of whole runs of a scene
/// with sim.duration shows that duration, as the frame of that time does.)
double shown_time(const std::vector<sim::BatchRun>& runs);

/// The running label of an animation frame at time t: "t = 1.25 s" (rounded to 0.01 s).
std::string time_label(double t);

/// Builds the figure of `scene` from its runs (as simulate_scene returns them).
SceneFigure build_scene_figure(const scene::Scene& scene, const std::vector<sim::BatchRun>& runs);

}  // namespace phasespace::figure

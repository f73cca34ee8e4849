#pragma once
// The phase-portrait overlays of a phase panel (analysis/phase_portrait.h) as plot items:
// equilibria, nullclines, the vector field of any force, streamlines, energy levels,
// separatrices, the reference solution, the Poincare section, and the wrapped angle display.

#include "plot/figure.h"
#include "plot/theme.h"
#include "scene/scene.h"
#include "sim/ensemble.h"

namespace phasespace::figure {

/// What is drawn under the orbits (p's limits set): energy levels, separatrices, streamlines,
/// nullclines, in that order, for spring 0 of `start` at time `t` [s] (the streamlines and the
/// nullcline v' = 0 of a force that depends on t are those of the frozen field f(t, q, v)).
void add_portrait_underlays(plot::Panel& p, const scene::Panel& spec, const sim::Ensemble& start,
                            const plot::Theme& theme, double t = 0);

/// What is drawn over the orbits: the reference solution of each of the first springs over
/// `duration` [s] from `start`, the Poincare section of each, and the equilibria of spring 0
/// in the window, one marker set and legend entry per class.
void add_portrait_overlays(plot::Panel& p, const scene::Panel& spec, const sim::Ensemble& start,
                           double duration, const plot::Theme& theme);

/// Arrows of the vector field (q', v') at time `t` [s] of spring 0 of a general force law on a
/// 13 x 13 grid over the window, scaled so that the longest spans 0.6 of a grid cell.
void add_general_flow_field(plot::Panel& p, const sim::Ensemble& start, const plot::Theme& theme,
                            double t = 0);

/// Whether `spec` draws the field of the force of `start` (flow field, streamlines or
/// nullclines) and that field moves with t: the force depends on t. A still then shows the
/// field at t = 0 and says so; an animation redraws it under the orbits every frame.
bool field_moves_with_t(const scene::Panel& spec, const sim::Ensemble& start);

/// The time at which a phase panel draws the flow field, streamlines and nullclines of the
/// force: an animation frame's `frame_t` [s] (the time of its last sample) when the field moves
/// with t, else 0 (one field for the whole run, drawn once in an animation).
double underlay_time(const scene::Panel& spec, const sim::Ensemble& start,
                     const scene::Animation* animation, double frame_t);

/// wrap_angle: every series, marker and arrow of the panel with q wrapped into (-pi, pi], a
/// series broken where the wrap jumps.
void wrap_panel_angles(plot::Panel& p);

}  // namespace phasespace::figure

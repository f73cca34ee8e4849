#pragma once
// An animation's growing curves in pieces (plot::Series::chunk): where each piece starts, which
// pieces no later frame changes, and which samples later frames still read.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "figure/samples.h"
#include "scene/scene.h"
#include "sim/run.h"

namespace phasespace::figure {

/// Frames per piece of a growing curve.
inline constexpr std::int64_t kFramesPerPiece = 4;

/// The sample where piece m of a growing curve starts: the last multiple of sim.every at or
/// before the step frame m * kFramesPerPiece shows.
std::size_t piece_start(const scene::Animation& a, const Samples& t, std::int64_t m);

/// The pieces of a trajectory that no later frame changes: those ending at or before its last
/// sample at a multiple of sim.every.
int finished_pieces(const scene::Animation& a, const Samples& t);

/// Whether a run's curves grow in pieces in an animation (`a` null: not an animation): no
/// trail, and pieces of at least two samples, so that they start at distinct samples.
bool grows_in_pieces(const scene::Animation* a, const Samples& t);

/// Whether a time panel's curves grow in pieces: nothing under them may change from frame to
/// frame (fixed limits, no exact curve over the run so far).
bool time_panel_grows(const scene::Panel& spec, const scene::Animation* a, const Samples& t);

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

}  // namespace phasespace::figure

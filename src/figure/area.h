#pragma once
// The phase-area overlay: an ensemble's convex hull at the start and at the end, and the
// measured area ratio next to det M^n, which Liouville's theorem says it equals.

#include <cstddef>

#include "figure/samples.h"
#include "plot/figure.h"
#include "sim/ensemble.h"
#include "sim/scheme.h"

namespace phasespace::figure {

/// Adds to `p` the hulls of the first `n` springs of `t` at its first and last sample (in the
/// muted colour and in `color`) and a note with their area ratio and det M^n of `scheme` at
/// `dt` on the spring of `start` (the first spring's m, k, c). Needs n >= 3.
void add_area_overlay(plot::Panel& p, const Samples& t, std::size_t n, const sim::Scheme& scheme,
                      double dt, const sim::Ensemble& start, plot::Color color,
                      const plot::Theme& theme);

}  // namespace phasespace::figure

#pragma once
// Axis ticks: "nice" steps (1, 2, 5 x 10^n) on linear axes, decades on log axes.

#include <string>
#include <utility>
#include <vector>

namespace phasespace::plot {

struct Ticks {
    std::vector<double> values;  ///< tick positions inside [lo, hi], ascending
    double step = 0;             ///< distance between ticks (linear axes), 0 for log axes
};

/// Ticks covering [lo, hi] at a 1, 2 or 5 x 10^n step giving about `target` intervals.
/// lo == hi or non-finite bounds give ticks around a sensible range instead of nothing.
Ticks nice_ticks(double lo, double hi, int target = 5);

/// Decade ticks 10^n inside [lo, hi] (lo > 0); thinned to at most `max_ticks`.
Ticks log_ticks(double lo, double hi, int max_ticks = 8);

/// A range containing [lo, hi] with ends on nice ticks; a single value or a non-finite
/// range is widened so it is never empty.
std::pair<double, double> nice_limits(double lo, double hi, int target = 5);

/// The label of a linear tick: as few decimals as the step needs ("0.25", "-1", "1500"),
/// scientific markup ("2×10^{-5}") for very large or small magnitudes, and a real minus sign.
std::string tick_label(double value, double step);

/// The label of a decade tick: "10^{n}" markup ("1" and "10" for n = 0, 1).
std::string log_tick_label(double value);

}  // namespace phasespace::plot

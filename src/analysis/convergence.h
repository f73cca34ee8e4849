#pragma once
// Measured order of accuracy: global error at a fixed time against dt.

#include <vector>

#include "analysis/exact.h"
#include "sim/scheme.h"

namespace phasespace::analysis {

struct ConvergencePoint {
    double dt = 0;     ///< [s]
    double error = 0;  ///< sqrt(dq^2 + (dv / omega0)^2) at time T [m]
};

struct ConvergenceStudy {
    std::vector<ConvergencePoint> points;  ///< dt from largest to smallest
    double slope = 0;                      ///< least-squares slope of log error against log dt
};

/// The global error sqrt(dq^2 + (dv / omega0)^2) [m] at time `duration` of `steps` steps of
/// `scheme` from `start`, against the exact solution.
double global_error(const sim::Scheme& scheme, double m, double k, double c, State start,
                    double duration, long steps);

/// Runs `scheme` from `start` to time `duration` with dt = duration / n for
/// n = steps0, 2 steps0, ..., 2^halvings steps0, and fits the order.
ConvergenceStudy measure_convergence(const sim::Scheme& scheme, double m, double k, double c,
                                     State start, double duration, long steps0, int halvings);

/// The global error at time `duration` at `points` time steps from dt_max down to dt_min, evenly
/// spaced in log dt and each rounded to end a whole number of steps at `duration`. A point whose
/// error is not finite or outside (1e-13, 1e3) m, round-off or blow-up rather than truncation
/// error, is left out.
std::vector<ConvergencePoint> error_sweep(const sim::Scheme& scheme, double m, double k, double c,
                                          State start, double duration, double dt_min,
                                          double dt_max, int points);

/// Least-squares slope of log(error) against log(dt).
double fit_loglog_slope(const std::vector<ConvergencePoint>& points);

/// The largest local-slope spread of the asymptotic range (see asymptotic_fit).
inline constexpr double kAsymptoticSpread = 0.01;

/// A fit of the order over the asymptotic range of a sweep.
struct AsymptoticFit {
    std::size_t first = 0, last = 0;  ///< the points fitted: [first, last] of the sweep
    double slope = 0;                 ///< least-squares log-log slope over them
    bool asymptotic = false;          ///< false: no 3 points agree, all points were fitted
};

/// The order of accuracy fitted where the error is in its asymptotic range: the local slopes
/// s_j = log(e_j+1 / e_j) / log(dt_j+1 / dt_j) of consecutive points of `points` (dt from
/// largest to smallest) are computed, and the fit uses the longest run of at least two
/// consecutive pairs whose local slopes differ by at most kAsymptoticSpread (the run at the
/// smallest dt among equally long ones). At large dt the higher-order terms bend the curve;
/// at the smallest dt of a high-order scheme round-off flattens it: both leave the range.
AsymptoticFit asymptotic_fit(const std::vector<ConvergencePoint>& points);

}  // namespace phasespace::analysis

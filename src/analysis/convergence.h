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

}  // namespace phasespace::analysis

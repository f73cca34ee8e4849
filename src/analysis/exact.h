#pragma once
// The exact solution of m q'' = -k q - c q' in every damping regime.

namespace phasespace::analysis {

enum class DampingRegime { undamped, underdamped, critically_damped, overdamped };

/// The regime of (m, k, c): c = 0, c^2 < 4 k m, c^2 = 4 k m (to 1e-12 relative), c^2 > 4 k m.
DampingRegime damping_regime(double m, double k, double c);

struct State {
    double q = 0;  ///< [m]
    double v = 0;  ///< [m/s]
};

/// The exact state at time t [s] from (q0, v0) at t = 0.
State exact_state(double m, double k, double c, State start, double t);

}  // namespace phasespace::analysis

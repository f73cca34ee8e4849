#pragma once
// The exact solution of m q'' = -k q - c q' in every damping regime, and its orbits.

#include <glm/vec2.hpp>
#include <utility>
#include <vector>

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

/// The half-widths (q amplitude [m], v amplitude [m/s]) of the undamped exact orbit through
/// (q0, v0): the ellipse of the spring's energy.
std::pair<double, double> exact_amplitudes(double m, double k, double q0, double v0);

/// 721 points (q, v) of the exact orbit from `start` over [0, duration] [s], or over one period
/// when undamped and the run is longer (the orbit closes).
std::vector<glm::dvec2> exact_orbit(double m, double k, double c, State start, double duration);

}  // namespace phasespace::analysis

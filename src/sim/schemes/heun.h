#pragma once
#include "sim/scheme.h"

namespace phasespace::sim {

/// Heun's method (explicit Runge-Kutta, order 2, 2 force evaluations), the notes' update:
///   k1 = f(Y),  k2 = f(Y + dt k1),  Y' = Y + dt/2 (k1 + k2).
/// Undamped, |R(i omega dt)|^2 = 1 + (omega dt)^4 / 4: orbits spiral out slowly.
const Scheme& heun();

}  // namespace phasespace::sim

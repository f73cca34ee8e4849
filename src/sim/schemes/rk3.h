#pragma once
#include "sim/scheme.h"

namespace phasespace::sim {

/// Kutta's third-order method (Runge-Kutta, order 3, 3 force evaluations):
///   k1 = f(Y),  k2 = f(Y + dt/2 k1),  k3 = f(Y - dt k1 + 2 dt k2),
///   Y' = Y + dt/6 (k1 + 4 k2 + k3).
const Scheme& rk3();

}  // namespace phasespace::sim

#pragma once
#include "sim/scheme.h"

namespace phasespace::sim {

/// Explicit midpoint (Runge-Kutta, order 2, 2 force evaluations):
///   k1 = f(Y),  k2 = f(Y + dt/2 k1),  Y' = Y + dt k2.
const Scheme& midpoint();

}  // namespace phasespace::sim

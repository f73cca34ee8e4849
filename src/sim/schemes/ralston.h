#pragma once
#include "sim/scheme.h"

namespace phasespace::sim {

/// Ralston's method (Runge-Kutta, order 2 with minimal error bound, 2 force evaluations):
///   k1 = f(Y),  k2 = f(Y + 2/3 dt k1),  Y' = Y + dt (k1/4 + 3 k2/4).
const Scheme& ralston();

}  // namespace phasespace::sim

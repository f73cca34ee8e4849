#pragma once
#include "sim/scheme.h"

namespace phasespace::sim {

/// Classic fourth-order Runge-Kutta (explicit, order 4, 4 force evaluations), the notes' update:
///   k1 = f(Y), k2 = f(Y + dt/2 k1), k3 = f(Y + dt/2 k2), k4 = f(Y + dt k3),
///   Y' = Y + dt/6 (k1 + 2 k2 + 2 k3 + k4).
/// Undamped and omega dt < 2.8, |R| is just below 1: orbits close up to a slow inward drift.
const Scheme& rk4();

}  // namespace phasespace::sim

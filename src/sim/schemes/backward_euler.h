#pragma once
#include "sim/scheme.h"

namespace phasespace::sim {

/// Backward Euler (implicit, order 1, 1 force evaluation), solved in closed form, the notes'
/// update extended by damping:
///   v' (1 + dt c/m + dt^2 k/m) = v - dt k/m q,   q' = q + dt v'.
/// Undamped, its energy shrinks by exactly 1 / (1 + dt^2 k/m) per step: orbits spiral in.
const Scheme& backward_euler();

}  // namespace phasespace::sim

#pragma once
#include "sim/scheme.h"

namespace phasespace::sim {

/// Velocity Verlet / leapfrog (explicit for c = 0, order 2, symplectic, 1 force evaluation with
/// the last one reused). With damping the first half kick is solved in closed form, which
/// keeps the step symmetric and second order:
///   v_h = (v - dt/2 k/m q) / (1 + dt/2 c/m),  q' = q + dt v_h,
///   v' = v_h - dt/2 k/m q' - dt/2 c/m v_h.
const Scheme& velocity_verlet();

}  // namespace phasespace::sim

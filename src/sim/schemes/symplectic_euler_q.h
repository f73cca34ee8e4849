#pragma once
#include "sim/scheme.h"

namespace phasespace::sim {

/// Symplectic Euler, position first (explicit, order 1, symplectic, 1 force evaluation):
///   q' = q + dt v,   v' = v - dt k/m q' - dt c/m v.
/// The adjoint of symplectic-euler; its ellipse tilts the other way.
const Scheme& symplectic_euler_q();

}  // namespace phasespace::sim

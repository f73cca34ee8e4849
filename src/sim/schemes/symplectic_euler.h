#pragma once
#include "sim/scheme.h"

namespace phasespace::sim {

/// Symplectic Euler, velocity first (explicit, order 1, symplectic, 1 force evaluation), the
/// notes' update: v' = v - dt k/m q - dt c/m v,   q' = q + dt v'.
/// Undamped, det M = 1 and it conserves m v^2/2 + k q^2/2 - dt k q v/2 exactly: closed,
/// tilted ellipses for dt < 2 / omega.
const Scheme& symplectic_euler();

}  // namespace phasespace::sim

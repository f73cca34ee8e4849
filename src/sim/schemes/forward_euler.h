#pragma once
#include "sim/scheme.h"

namespace phasespace::sim {

/// Forward Euler (explicit, order 1, 1 force evaluation), the notes' update:
///   v' = v - dt k/m q - dt c/m v,   q' = q + dt v.
/// Undamped, its energy grows by exactly 1 + dt^2 k/m per step: orbits spiral out for any dt.
const Scheme& forward_euler();

}  // namespace phasespace::sim

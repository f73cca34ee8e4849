#pragma once
#include "sim/scheme.h"

namespace phasespace::sim {

/// Implicit midpoint (implicit, order 2, symplectic, A-stable, 1 force evaluation), solved in
/// closed form: Y' = Y + dt f((Y + Y')/2). With h = dt/2,
///   v' (1 + h c/m + h^2 k/m) = v (1 - h c/m - h^2 k/m) - dt k/m q,   q' = q + h (v + v').
/// Undamped, |eigenvalues| = 1 for every dt: closed orbits with a phase lag.
const Scheme& implicit_midpoint();

}  // namespace phasespace::sim

#pragma once
#include "sim/scheme.h"

namespace phasespace::sim {

/// Yoshida's fourth-order symplectic integrator (order 4, symplectic, 3 force evaluations): the
/// composition of three velocity-Verlet steps of w1 dt, w0 dt, w1 dt with
/// w1 = 1 / (2 - 2^(1/3)), w0 = -2^(1/3) w1.
const Scheme& yoshida4();

}  // namespace phasespace::sim

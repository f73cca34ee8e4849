#pragma once
// The modified energies that symplectic schemes conserve exactly on the undamped spring, and
// the ellipses (their level sets) that the schemes' orbits lie on.

#include <glm/vec2.hpp>
#include <vector>

#include "sim/scheme.h"

namespace phasespace::analysis {

/// The value of `form` at (q, v) for time step dt [J]; ModifiedEnergy::none is the energy.
double modified_energy(sim::ModifiedEnergy form, double m, double k, double dt, double q, double v);

/// 721 points (q, v) around the level set of `form` through `start`: the orbit a scheme that
/// conserves `form` keeps to at time step dt [s].
std::vector<glm::dvec2> modified_energy_ellipse(sim::ModifiedEnergy form, double m, double k,
                                                double dt, glm::dvec2 start);

}  // namespace phasespace::analysis

#pragma once
// analysis/: the mathematics of the model and its schemes, on trajectories, states and step
// matrices, with no drawing in it: energies and the modified energies symplectic schemes
// conserve (energy.h, invariants.h), the exact solution and its orbits (exact.h), a step as a
// 2x2 matrix (step_matrix.h), stability regions (stability.h), measured order of accuracy
// (convergence.h), hulls and areas of point sets (geometry.h). It may use core and sim only;
// plot, scene and render draw what it computes.

#include "analysis/convergence.h"
#include "analysis/energy.h"
#include "analysis/exact.h"
#include "analysis/geometry.h"
#include "analysis/invariants.h"
#include "analysis/stability.h"
#include "analysis/step_matrix.h"

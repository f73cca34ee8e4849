#pragma once
// The analysis of a general force law (sim/force.h): the energy a spring conserves under it,
// its equilibria in a window with their classification, and each scheme's step linearised at
// an equilibrium.

#include <cstddef>
#include <optional>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "sim/ensemble.h"
#include "sim/scheme.h"

namespace phasespace::analysis {

/// Spring i's energy m v^2 / 2 + V(q) at (q, v) under the ensemble's force law (k q^2 / 2 for
/// the linear one); nullopt when the law has no conserved energy (it depends on v or t).
std::optional<double> spring_energy(const sim::Ensemble& e, std::size_t i, double q, double v);

/// The variables of spring i for ForceLaw's tree (t, q, v, m, k, c, params) at (t, q, v).
std::vector<double> spring_variables(const sim::Ensemble& e, std::size_t i, double t, double q,
                                     double v);

enum class EquilibriumKind {
    centre,
    saddle,
    stable_focus,
    unstable_focus,
    stable_node,
    unstable_node,
    degenerate
};

std::string_view equilibrium_name(EquilibriumKind kind);

/// A rest point (q*, 0), f(0, q*, 0) = 0, with the Jacobian of (q, v)' = (v, f / m) there.
struct Equilibrium {
    double q = 0;
    double fq = 0, fv = 0;  ///< df/dq [N/m], df/dv [N s/m] at (q*, 0)
    EquilibriumKind kind = EquilibriumKind::degenerate;
};

/// The equilibria of spring i's law in [q_min, q_max], ascending: sign changes of f(0, q, 0)
/// on 4096 intervals, refined by bisection to machine precision, classified from tr J = fv / m
/// and det J = -fq / m. Empty for a law that depends on t.
std::vector<Equilibrium> equilibria(const sim::Ensemble& e, std::size_t i, double q_min,
                                    double q_max);

/// One step of `scheme`, as the general-force stepper takes it, on the linearised law
/// f = fq q + fv v of mass m: the 2x2 matrix (q', v') = M (q, v), its spectral radius.
struct LinearisedStep {
    Eigen::Matrix2d matrix;
    double spectral_radius = 0;
};
LinearisedStep linearised_step(const sim::Scheme& scheme, double dt, double m, double fq,
                               double fv);

}  // namespace phasespace::analysis

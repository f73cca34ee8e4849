#pragma once
// An ensemble of independent springs m q'' = -k q - c q', held as columns.

#include <cstddef>
#include <vector>

#include "sim/force.h"

namespace phasespace::sim {

/// Default memory budget for an ensemble and its trajectory [bytes].
inline constexpr std::size_t kDefaultMemoryBudget = std::size_t{2} << 30;

/// Structure of arrays, one entry per spring.
struct Ensemble {
    std::vector<double> q;  ///< positions [m]
    std::vector<double> v;  ///< velocities [m/s]
    std::vector<double> m;  ///< masses [kg], > 0
    std::vector<double> k;  ///< stiffnesses [N/m], > 0
    std::vector<double> c;  ///< damping coefficients [N s/m], >= 0
    /// The force law; null or linear without drive: m q'' = -k q - c q' (the schemes' kernels)
    ForcePtr force;
    /// The force law's parameter columns, one per force->params(), each of size() values
    std::vector<std::vector<double>> p;

    /// Whether the springs follow a law other than the linear one (sim/force_step.h).
    bool general_force() const { return force && !force->is_linear(); }

    std::size_t size() const { return q.size(); }
    /// Appends one spring.
    void add(double q0, double v0, double mass, double stiffness, double damping);
    /// Reserves room for n springs.
    void reserve(std::size_t n);
};

/// Bytes an ensemble of n springs takes.
constexpr double ensemble_bytes(double n) { return n * 5 * sizeof(double); }

/// Throws InvalidInput naming the first invalid value: an empty ensemble, columns of
/// different lengths, m or k not finite and positive (k only finite under a general force; a
/// parameter column not finite), c not finite and >= 0, q or v not finite. A message names
/// spring first_spring + i for the ensemble's spring i (a block of a larger ensemble).
void validate(const Ensemble& ensemble, std::size_t first_spring = 0);

/// validate() without the q and v checks: for the state a run has reached, where springs that
/// overflowed hold non-finite values (sim::resume).
void validate_parameters(const Ensemble& ensemble);

}  // namespace phasespace::sim

#pragma once
// A scheme's step as a 2x2 matrix for the linear model, and what it says about the orbits.

#include <Eigen/Dense>
#include <optional>
#include <string_view>

#include "core/names.h"
#include "sim/scheme.h"

namespace phasespace::analysis {

/// The matrix M of one step, Y' = M Y, in the notes' state order Y = (v, q), measured by
/// stepping the unit states through the scheme's own kernel (in extended precision, rounded
/// to double here).
Eigen::Matrix2d step_matrix(const sim::Scheme& scheme, double dt, double m, double k, double c);

/// What the orbits do under repeated steps:
///  - spirals out / spirals in: the spectral radius is above / below 1 (growth or decay by a
///    factor per step, whether the eigenvalues are a complex pair or real);
///  - closed: the step preserves area exactly (det M = 1; see analyse_step) and its eigenvalues
///    lie on the unit circle with a full set of eigenvectors: orbits stay on an ellipse;
///  - grows linearly: area preserved, but a double eigenvalue +-1 with a Jordan block (e.g.
///    symplectic Euler or Verlet at omega dt = 2): the amplitude grows like n, not like r^n.
enum class Verdict { spirals_out, spirals_in, closed, grows_linearly };

inline constexpr auto kVerdictNames = name_table<Verdict>({
    {Verdict::spirals_out, "spirals out"},
    {Verdict::spirals_in, "spirals in"},
    {Verdict::closed, "closed"},
    {Verdict::grows_linearly, "grows linearly"},
});

/// "spirals out", "spirals in", "closed" or "grows linearly".
std::string_view verdict_name(Verdict verdict);

struct StepAnalysis {
    Eigen::Matrix2d matrix;        ///< M rounded to double
    double determinant = 0;        ///< det M: the phase-area factor per step
    double det_minus_one = 0;      ///< det M - 1, without cancellation (0: area preserved)
    double spectral_radius = 0;    ///< largest |eigenvalue|: growth factor per step
    double radius_minus_one = 0;   ///< spectral radius - 1, without cancellation
    bool area_preserving = false;  ///< det M = 1 by structure (symplectic scheme, c = 0)
    bool defective = false;        ///< a double eigenvalue with one eigenvector (Jordan block)
    /// The numerical solution oscillates: complex eigenvalues, or a dominant negative real one
    /// (the sign flips every step: period 2 dt).
    bool oscillates = false;
    double phase_per_step = 0;  ///< arg of the dominant eigenvalue [rad]: 0 or pi when real
    /// The exact solution's damped angular frequency times dt [rad]; nullopt when the exact
    /// solution does not oscillate (critically or over-damped).
    std::optional<double> exact_phase_per_step;
    /// T_num / T_exact - 1, T_num = 2 pi dt / phase_per_step the numerical period and T_exact
    /// = 2 pi / omega_d the exact (damped) period; nullopt when either does not oscillate.
    std::optional<double> period_error;
    /// omega_num / omega_d - 1 = phase_per_step / exact_phase_per_step - 1; nullopt likewise.
    std::optional<double> frequency_error;
    Verdict verdict = Verdict::closed;
};

/// Analyses the step of `scheme` at (dt, m, k, c), in quadruple precision (sim::Real):
/// det M - 1 = tr N + det N and |lambda| - 1 from N = M - I by cancellation-free formulas, so a
/// drift of 1e-14 (or 1e-25) per step keeps its sign and leading digits. "closed" and "grows
/// linearly" need det M = 1 exactly: by structure (SchemeInfo::symplectic and c = 0), or
/// because the double inputs cannot tell it from 1 (its sign flips when dt, k/m, c/m move by
/// 4 ulp: forward Euler at dt = c/k). Likewise a double eigenvalue is recognised when the
/// discriminant (tr M / 2)^2 - det M is zero as far as the inputs tell, so that dt = 0.2 at
/// k/m = 100 (omega dt = 2 up to the rounding of 0.2) is the collision at -1 it was meant to
/// be.
StepAnalysis analyse_step(const sim::Scheme& scheme, double dt, double m, double k, double c);

}  // namespace phasespace::analysis

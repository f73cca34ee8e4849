#pragma once
// A scheme's step as a 2x2 matrix for the linear model, and what it says about the orbits.

#include <Eigen/Dense>
#include <string_view>

#include "core/names.h"
#include "sim/scheme.h"

namespace phasespace::analysis {

/// The matrix M of one step, Y' = M Y, in the notes' state order Y = (v, q), measured by
/// stepping the unit states through the scheme itself.
Eigen::Matrix2d step_matrix(const sim::Scheme& scheme, double dt, double m, double k, double c);

/// Whether orbits grow, shrink or keep their size.
enum class Verdict { spirals_out, spirals_in, closed };

inline constexpr auto kVerdictNames = name_table<Verdict>({
    {Verdict::spirals_out, "spirals out"},
    {Verdict::spirals_in, "spirals in"},
    {Verdict::closed, "closed"},
});

/// "spirals out", "spirals in" or "closed".
std::string_view verdict_name(Verdict verdict);

struct StepAnalysis {
    Eigen::Matrix2d matrix;
    double determinant = 0;           ///< phase-area factor per step
    double spectral_radius = 0;       ///< largest |eigenvalue|: growth factor per step
    double phase_per_step = 0;        ///< |arg| of the eigenvalues [rad], 0 or pi when real
    double exact_phase_per_step = 0;  ///< the exact solution's damped frequency times dt [rad]
    double period_error = 0;  ///< phase_per_step / exact - 1 (0 when the exact is not oscillating)
    Verdict verdict = Verdict::closed;
};

/// Analyses the step of `scheme` at (dt, m, k, c). `closed` means |radius - 1| <= tolerance.
StepAnalysis analyse_step(const sim::Scheme& scheme, double dt, double m, double k, double c,
                          double tolerance = 1e-12);

}  // namespace phasespace::analysis

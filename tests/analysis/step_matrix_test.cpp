// Step matrices against their closed forms, and the verdicts they give.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "analysis/step_matrix.h"
#include "sim/registry.h"

namespace phasespace {
namespace {

TEST(StepMatrix, ForwardEulerIsIdentityPlusDtTimesTheSystemMatrix) {
    const double m = 2, k = 8, dt = 0.1;  // k/m = 4
    const Eigen::Matrix2d M =
        analysis::step_matrix(*sim::find_scheme("forward-euler"), dt, m, k, 0);
    EXPECT_DOUBLE_EQ(M(0, 0), 1);
    EXPECT_DOUBLE_EQ(M(0, 1), -dt * 4);
    EXPECT_DOUBLE_EQ(M(1, 0), dt);
    EXPECT_DOUBLE_EQ(M(1, 1), 1);
}

TEST(StepMatrix, SymplecticEulerMatchesItsClosedForm) {
    const double m = 1, k = 100, dt = 0.01, w2 = 100;
    const Eigen::Matrix2d M =
        analysis::step_matrix(*sim::find_scheme("symplectic-euler"), dt, m, k, 0);
    EXPECT_NEAR(M(0, 0), 1, 1e-15);
    EXPECT_NEAR(M(0, 1), -dt * w2, 1e-15);
    EXPECT_NEAR(M(1, 0), dt, 1e-15);
    EXPECT_NEAR(M(1, 1), 1 - dt * dt * w2, 1e-15);
}

TEST(StepMatrix, DeterminantsAreThePhaseAreaFactors) {
    const double m = 1, k = 100, dt = 0.01, z2 = dt * dt * k / m;
    auto det = [&](const char* n, double c = 0) {
        return analysis::analyse_step(*sim::find_scheme(n), dt, m, k, c).determinant;
    };
    EXPECT_NEAR(det("forward-euler"), 1 + z2, 1e-15);
    EXPECT_NEAR(det("backward-euler"), 1 / (1 + z2), 1e-15);
    EXPECT_NEAR(det("heun"), 1 + z2 * z2 / 4, 1e-15);
    EXPECT_NEAR(
        det("rk4"),
        std::pow(1 - z2 / 2 + z2 * z2 / 24, 2) + std::pow(std::sqrt(z2) - std::pow(z2, 1.5) / 6, 2),
        1e-15);
    // damped symplectic Euler shrinks area by 1 - dt c / m per step
    EXPECT_NEAR(det("symplectic-euler", 0.5), 1 - dt * 0.5 / m, 1e-15);
}

TEST(StepMatrix, VerdictsAtTheLectureSpring) {
    const double m = 1, k = 100, dt = 0.01;
    auto verdict = [&](const char* n) {
        return analysis::analyse_step(*sim::find_scheme(n), dt, m, k, 0).verdict;
    };
    EXPECT_EQ(verdict("forward-euler"), analysis::Verdict::spirals_out);
    EXPECT_EQ(verdict("heun"), analysis::Verdict::spirals_out);
    EXPECT_EQ(verdict("rk4"), analysis::Verdict::spirals_in);
    EXPECT_EQ(verdict("backward-euler"), analysis::Verdict::spirals_in);
    EXPECT_EQ(verdict("symplectic-euler"), analysis::Verdict::closed);
}

TEST(StepMatrix, SymplecticEulerIsUnstableBeyondTwoOverOmega) {
    const auto& s = *sim::find_scheme("symplectic-euler");
    EXPECT_EQ(analysis::analyse_step(s, 0.19, 1, 100, 0).verdict, analysis::Verdict::closed);
    EXPECT_EQ(analysis::analyse_step(s, 0.21, 1, 100, 0).verdict, analysis::Verdict::spirals_out);
}

TEST(StepMatrix, PhasePerStepAndPeriodError) {
    const double m = 1, k = 1, dt = 0.1;
    const auto a = analysis::analyse_step(*sim::find_scheme("symplectic-euler"), dt, m, k, 0);
    // trace = 2 - dt^2 => cos(theta) = 1 - dt^2 / 2
    EXPECT_NEAR(a.phase_per_step, std::acos(1 - dt * dt / 2), 1e-14);
    EXPECT_NEAR(a.exact_phase_per_step, dt, 1e-15);
    EXPECT_NEAR(a.period_error, std::acos(1 - dt * dt / 2) / dt - 1, 1e-13);
    EXPECT_GT(a.period_error, 0);
}

}  // namespace
}  // namespace phasespace

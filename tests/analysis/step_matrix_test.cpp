// Step matrices against their closed forms, and the verdicts they give.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <utility>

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

TEST(StepMatrix, PhasePerStepPeriodAndFrequencyError) {
    const double m = 1, k = 1, dt = 0.1;
    const auto a = analysis::analyse_step(*sim::find_scheme("symplectic-euler"), dt, m, k, 0);
    // trace = 2 - dt^2 => cos(theta) = 1 - dt^2 / 2; the period 2 pi dt / theta is shorter
    const double theta = std::acos(1 - dt * dt / 2);
    EXPECT_NEAR(a.phase_per_step, theta, 1e-14);
    ASSERT_TRUE(a.exact_phase_per_step.has_value());
    EXPECT_NEAR(*a.exact_phase_per_step, dt, 1e-15);
    ASSERT_TRUE(a.period_error && a.frequency_error);
    EXPECT_NEAR(*a.period_error, dt / theta - 1, 1e-13);
    EXPECT_NEAR(*a.frequency_error, theta / dt - 1, 1e-13);
    EXPECT_LT(*a.period_error, 0);
}

// The numbers the issue quotes for the old "period error" (+0.047 and -0.21, the frequency
// error with the sign flipped): at omega dt = 1 symplectic Euler closes its orbit in 6 steps
// (theta = pi / 3: T = 0.6 s against 0.628 s), forward Euler turns by pi / 4 per step.
TEST(StepMatrix, PeriodErrorIsTheRatioOfPeriodsMinusOne) {
    const auto se = analysis::analyse_step(*sim::find_scheme("symplectic-euler"), 0.1, 1, 100, 0);
    ASSERT_TRUE(se.period_error);
    EXPECT_NEAR(*se.period_error, 3 / std::numbers::pi - 1, 1e-15);  // -0.0451
    EXPECT_NEAR(*se.period_error, -0.045, 1e-3);
    const auto fe = analysis::analyse_step(*sim::find_scheme("forward-euler"), 0.1, 1, 100, 0);
    ASSERT_TRUE(fe.period_error);
    EXPECT_NEAR(*fe.period_error, 4 / std::numbers::pi - 1, 1e-15);  // +0.273
    EXPECT_NEAR(*fe.period_error, 0.27, 5e-3);
}

TEST(StepMatrix, ADoubleEigenvalueMinusOneGrowsLinearly) {
    for (const char* n : {"symplectic-euler", "symplectic-euler-q", "velocity-verlet"}) {
        // dt = 1/4, k/m = 64: omega dt = 2 exactly in binary; and dt = 0.2, k = 100 as typed
        for (const auto& [dt, k] : {std::pair{0.25, 64.0}, std::pair{0.2, 100.0}}) {
            const auto a = analysis::analyse_step(*sim::find_scheme(n), dt, 1, k, 0);
            EXPECT_EQ(a.verdict, analysis::Verdict::grows_linearly) << n << " dt " << dt;
            EXPECT_TRUE(a.defective) << n;
            EXPECT_EQ(a.radius_minus_one, 0) << n;
            EXPECT_EQ(a.phase_per_step, std::numbers::pi) << n;
        }
        EXPECT_EQ(analysis::analyse_step(*sim::find_scheme(n), 0.199, 1, 100, 0).verdict,
                  analysis::Verdict::closed);
        EXPECT_EQ(analysis::analyse_step(*sim::find_scheme(n), 0.201, 1, 100, 0).verdict,
                  analysis::Verdict::spirals_out);
    }
}

TEST(StepMatrix, TinyDriftsKeepTheirSign) {
    // RK4: det M = 1 - z^6 / 72 + z^8 / 576 (z = omega dt = 0.01): -1.39e-14
    const auto rk4 = analysis::analyse_step(*sim::find_scheme("rk4"), 0.001, 1, 100, 0);
    const double z = 0.01;
    EXPECT_NEAR(rk4.det_minus_one, -std::pow(z, 6) / 72 + std::pow(z, 8) / 576, 1e-19);
    EXPECT_EQ(rk4.verdict, analysis::Verdict::spirals_in);
    // Heun: det M = 1 + z^4 / 4 (z = 1e-3): 2.5e-13
    const auto heun = analysis::analyse_step(*sim::find_scheme("heun"), 1e-4, 1, 100, 0);
    EXPECT_NEAR(heun.det_minus_one, 2.5e-13, 1e-18);
    EXPECT_EQ(heun.verdict, analysis::Verdict::spirals_out);
    EXPECT_NEAR(heun.radius_minus_one, 1.25e-13, 1e-18);
    // RK4 at omega dt = 1e-3: det M - 1 = -1.4e-20, far below double's 1e-16
    const auto tiny = analysis::analyse_step(*sim::find_scheme("rk4"), 1e-4, 1, 100, 0);
    EXPECT_NEAR(tiny.det_minus_one, -1e-18 / 72, 1e-26);
    EXPECT_EQ(tiny.verdict, analysis::Verdict::spirals_in);
}

TEST(StepMatrix, ForwardEulerIsNeutralAtDtEqualToCOverK) {
    // det M = 1 - dt c/m + dt^2 k/m = 1 at dt = c/k (here 0.02 = 2 / 100): closed at the
    // decimal inputs, although 0.02 in binary is off by 1e-18
    const auto a = analysis::analyse_step(*sim::find_scheme("forward-euler"), 0.02, 1, 100, 2);
    EXPECT_EQ(a.det_minus_one, 0);
    EXPECT_EQ(a.verdict, analysis::Verdict::closed);
    EXPECT_EQ(analysis::analyse_step(*sim::find_scheme("forward-euler"), 0.021, 1, 100, 2).verdict,
              analysis::Verdict::spirals_out);
    EXPECT_EQ(analysis::analyse_step(*sim::find_scheme("forward-euler"), 0.019, 1, 100, 2).verdict,
              analysis::Verdict::spirals_in);
}

TEST(StepMatrix, PeriodIsUndefinedWhenTheExactSolutionDoesNotOscillate) {
    for (const double c : {20.0, 50.0}) {  // critical (c^2 = 4 k m) and over-damped
        const auto a = analysis::analyse_step(*sim::find_scheme("rk4"), 0.01, 1, 100, c);
        EXPECT_FALSE(a.exact_phase_per_step.has_value()) << c;
        EXPECT_FALSE(a.period_error.has_value()) << c;
        EXPECT_FALSE(a.frequency_error.has_value()) << c;
        EXPECT_EQ(a.verdict, analysis::Verdict::spirals_in);
    }
}

}  // namespace
}  // namespace phasespace

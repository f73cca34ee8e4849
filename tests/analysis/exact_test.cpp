// The exact solutions satisfy the ODE and the initial conditions in every damping regime.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "analysis/exact.h"

namespace phasespace {
namespace {

struct Regime {
    double m, k, c;
    analysis::DampingRegime regime;
};

void PrintTo(const Regime& r, std::ostream* os) {
    *os << "m=" << r.m << " k=" << r.k << " c=" << r.c;
}

std::string regime_name(const ::testing::TestParamInfo<Regime>& info) {
    static const char* const kNames[] = {"undamped", "underdamped", "critically_damped",
                                         "overdamped"};
    return kNames[static_cast<int>(info.param.regime)];
}

class ExactSolution : public ::testing::TestWithParam<Regime> {};

TEST_P(ExactSolution, SatisfiesTheOdeAndStartsAtTheInitialState) {
    const auto [m, k, c, regime] = GetParam();
    EXPECT_EQ(analysis::damping_regime(m, k, c), regime);
    const analysis::State y0{0.8, -1.7};
    const analysis::State at0 = analysis::exact_state(m, k, c, y0, 0);
    EXPECT_NEAR(at0.q, y0.q, 1e-14);
    EXPECT_NEAR(at0.v, y0.v, 1e-14);
    const double h = 1e-5;
    for (double t : {0.1, 0.37, 1.0, 2.5}) {
        const auto minus = analysis::exact_state(m, k, c, y0, t - h);
        const auto mid = analysis::exact_state(m, k, c, y0, t);
        const auto plus = analysis::exact_state(m, k, c, y0, t + h);
        const double dq = (plus.q - minus.q) / (2 * h), dv = (plus.v - minus.v) / (2 * h);
        const double scale = std::abs(y0.q) * k + std::abs(y0.v) * (c + std::sqrt(k * m));
        EXPECT_NEAR(dq, mid.v, 1e-7 * (1 + std::abs(mid.v))) << "t=" << t;
        // residual of m q'' + c q' + k q = 0
        EXPECT_NEAR(m * dv + c * mid.v + k * mid.q, 0, 1e-7 * scale) << "t=" << t;
    }
}

INSTANTIATE_TEST_SUITE_P(Regimes, ExactSolution,
                         ::testing::Values(Regime{1, 100, 0, analysis::DampingRegime::undamped},
                                           Regime{2, 8, 1.5, analysis::DampingRegime::underdamped},
                                           Regime{1, 4, 4,
                                                  analysis::DampingRegime::critically_damped},
                                           Regime{1, 4, 10, analysis::DampingRegime::overdamped}),
                         regime_name);

TEST(ExactSolution, UndampedIsACircleOfPeriodTwoPiOverOmega) {
    const double m = 1, k = 100;
    const double period = 2 * M_PI / 10;
    const auto y = analysis::exact_state(m, k, 0, {1, 0}, period);
    EXPECT_NEAR(y.q, 1, 1e-12);
    EXPECT_NEAR(y.v, 0, 1e-11);
    const auto quarter = analysis::exact_state(m, k, 0, {1, 0}, period / 4);
    EXPECT_NEAR(quarter.q, 0, 1e-12);
    EXPECT_NEAR(quarter.v, -10, 1e-11);
}

}  // namespace
}  // namespace phasespace

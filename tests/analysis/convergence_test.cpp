// Measured order of accuracy against the registry's claim.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../sim/test_util.h"
#include "analysis/convergence.h"
#include "sim/registry.h"

namespace phasespace {
namespace {

class Convergence : public ::testing::TestWithParam<std::string> {};

TEST_P(Convergence, MeasuredOrderMatchesTheRegistryUndamped) {
    const sim::SchemePtr scheme = sim::find_scheme(GetParam());
    const sim::Scheme& s = *scheme;
    const auto study = analysis::measure_convergence(s, 1, 4, 0, {1, 0.5}, 1.0, 64, 4);
    EXPECT_NEAR(study.slope, s.info().order, 0.15) << s.info().name;
    // the errors shrink (not a flat line at round-off)
    EXPECT_LT(study.points.back().error, study.points.front().error * 0.5);
}

TEST_P(Convergence, MeasuredOrderMatchesTheRegistryDamped) {
    const sim::SchemePtr scheme = sim::find_scheme(GetParam());
    const sim::Scheme& s = *scheme;
    const auto study = analysis::measure_convergence(s, 1.5, 6, 0.9, {-0.5, 2}, 1.0, 64, 4);
    EXPECT_NEAR(study.slope, s.info().order, 0.15) << s.info().name;
}

INSTANTIATE_TEST_SUITE_P(AllSchemes, Convergence, ::testing::ValuesIn(test::builtin_scheme_names()),
                         test::scheme_param_name);

TEST(Convergence, SlopeFitRecoversAKnownPowerLaw) {
    std::vector<analysis::ConvergencePoint> pts;
    for (double dt : {0.1, 0.05, 0.025, 0.0125}) pts.push_back({dt, 3 * dt * dt * dt});
    EXPECT_NEAR(analysis::fit_loglog_slope(pts), 3.0, 1e-12);
}

}  // namespace
}  // namespace phasespace

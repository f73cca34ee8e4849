// Stability regions: |R(z)| of a scheme and the boundary |R| = 1 traced by marching squares.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/stability.h"
#include "sim/registry.h"

namespace phasespace {
namespace {

TEST(Stability, ForwardEulerAmplificationIsTheModulusOfOnePlusZ) {
    const sim::SchemePtr fe = sim::find_scheme("forward-euler");
    for (const auto& [x, y] : {std::pair{-1.0, 0.5}, {0.3, 2.0}, {-2.5, -1.0}})
        EXPECT_NEAR(analysis::amplification(*fe, x, y), std::hypot(1 + x, y), 1e-12);
}

TEST(Stability, ForwardEulerBoundaryLiesOnTheUnitCircleAroundMinusOne) {
    const auto pts = analysis::stability_boundary(*sim::find_scheme("forward-euler"), {-4.0, 1.5},
                                                  {-3.5, 3.5}, 111, 141);
    ASSERT_EQ(pts.size() % 3, 0u);
    ASSERT_GT(pts.size(), 90u);
    for (std::size_t i = 0; i < pts.size(); i += 3) {
        EXPECT_TRUE(std::isnan(pts[i + 2].x) && std::isnan(pts[i + 2].y));
        for (std::size_t j = i; j < i + 2; ++j)  // within a cell's curvature error of the circle
            EXPECT_NEAR(std::hypot(pts[j].x + 1, pts[j].y), 1.0, 2e-3);
    }
}

TEST(Stability, RungeKutta4ReachesFurtherUpTheImaginaryAxisThanHeun) {
    // the imaginary-axis reach of |R| <= 1: none for Heun, 2 sqrt(2) for RK4
    const sim::SchemePtr heun = sim::find_scheme("heun"), rk4 = sim::find_scheme("rk4");
    EXPECT_GT(analysis::amplification(*heun, 0, 1), 1);
    EXPECT_LE(analysis::amplification(*rk4, 0, 2.8), 1);
    EXPECT_GT(analysis::amplification(*rk4, 0, 2.9), 1);
}

}  // namespace
}  // namespace phasespace

// Stability regions: |R(z)| of a scheme and the boundary |R| = 1 traced by marching squares.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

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

namespace phasespace {
namespace {

// Stability functions, coincidences, shaded regions and stability limits, against closed
// forms: R(z) = 1 + z (forward Euler), 1 / (1 - z) (backward Euler); limits on the imaginary
// axis sqrt(3) (RK3), 2 sqrt(2) (RK4); 2 for symplectic Euler and Verlet (trace 2 - x^2);
// Yoshida 4's 1.5734 (literature value of its harmonic-oscillator limit).
TEST(StabilityFunctions, OnlyRungeKuttaLikeSchemesHaveOne) {
    for (const sim::SchemePtr& s : sim::builtin_schemes()) {
        const bool partitioned = s->info().symplectic && !s->info().implicit;
        EXPECT_EQ(analysis::has_stability_function(*s), !partitioned) << s->info().name;
    }
}

TEST(StabilityFunctions, CoincidentSchemesAreFoundFromTheirSteps) {
    std::vector<sim::SchemePtr> all(sim::builtin_schemes().begin(), sim::builtin_schemes().end());
    std::vector<const sim::Scheme*> raw;
    for (const auto& s : all) raw.push_back(s.get());
    std::vector<std::vector<std::string>> groups;
    for (const auto& g : analysis::coincident_groups(raw)) {
        std::vector<std::string> names;
        for (std::size_t i : g) names.push_back(all[i]->info().name);
        if (names.size() > 1) groups.push_back(names);
    }
    using V = std::vector<std::string>;
    EXPECT_EQ(groups, (std::vector<V>{V{"heun", "midpoint", "ralston"}, V{"rk4", "rk38"}}));
}

TEST(StabilityFunctions, ShadedRegionsCoverTheStableSet) {
    // forward Euler: the disc |1 + z| <= 1, area pi
    auto area = [](const std::vector<std::vector<glm::dvec2>>& polys) {
        double a = 0;
        for (const auto& p : polys)
            for (std::size_t i = 0; i < p.size(); ++i) {
                const auto& u = p[i];
                const auto& v = p[(i + 1) % p.size()];
                a += 0.5 * (u.x * v.y - v.x * u.y);
            }
        return std::abs(a);
    };
    const auto fe = analysis::stable_polygons(*sim::find_scheme("forward-euler"), {-4.5, 2.5},
                                              {-3.5, 3.5}, 241, 321);
    EXPECT_EQ(fe.size(), 1u);
    EXPECT_NEAR(area(fe), std::numbers::pi, 0.02);
    // backward Euler: the window minus the disc |z - 1| < 1, in four pieces
    const auto be = analysis::stable_polygons(*sim::find_scheme("backward-euler"), {-4.5, 2.5},
                                              {-3.5, 3.5}, 241, 321);
    EXPECT_EQ(be.size(), 4u);
    EXPECT_NEAR(area(be), 7.0 * 7.0 - std::numbers::pi, 0.03);
}

TEST(StabilityFunctions, LabelPointsLieInsideTheStableRegion) {
    for (const char* n : {"forward-euler", "rk4", "backward-euler", "implicit-midpoint"}) {
        const auto& s = *sim::find_scheme(n);
        const auto at = analysis::stable_label_point(s, {-4.5, 2.5}, {-3.5, 3.5}, 110, 140);
        ASSERT_TRUE(at.has_value()) << n;
        EXPECT_LT(analysis::amplification(s, at->x, at->y), 0.999) << n;
    }
}

TEST(StabilityLimits, AreComputedNotTyped) {
    auto limit = [](const char* n) { return analysis::stability_limit(*sim::find_scheme(n)); };
    EXPECT_EQ(limit("forward-euler"), 0.0);
    EXPECT_EQ(limit("heun"), 0.0);
    EXPECT_FALSE(limit("backward-euler").has_value());
    EXPECT_FALSE(limit("implicit-midpoint").has_value());
    EXPECT_NEAR(*limit("symplectic-euler"), 2.0, 1e-9);
    EXPECT_NEAR(*limit("symplectic-euler-q"), 2.0, 1e-9);
    EXPECT_NEAR(*limit("velocity-verlet"), 2.0, 1e-9);
    EXPECT_NEAR(*limit("rk3"), std::sqrt(3.0), 1e-9);
    EXPECT_NEAR(*limit("rk4"), 2 * std::sqrt(2.0), 1e-9);
    EXPECT_NEAR(*limit("yoshida4"), 1.5734, 1e-4);
}

TEST(StabilityLimits, SymplecticEulersEigenvaluesCollideAtMinusOne) {
    const auto& se = *sim::find_scheme("symplectic-euler");
    const auto at2 = analysis::eigenvalues(se, 2.0);
    EXPECT_NEAR(at2[0].real(), -1, 1e-7);
    EXPECT_NEAR(at2[1].real(), -1, 1e-7);
    // below: on the unit circle, cos theta = 1 - x^2 / 2
    const auto at1 = analysis::eigenvalues(se, 1.0);
    EXPECT_NEAR(std::abs(at1[0]), 1, 1e-14);
    EXPECT_NEAR(at1[0].real(), 0.5, 1e-14);
}

}  // namespace
}  // namespace phasespace

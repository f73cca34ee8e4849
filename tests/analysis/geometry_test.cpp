// Hulls and areas of phase-space point sets.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "analysis/geometry.h"

namespace phasespace {
namespace {

using glm::dvec2;

double signed_area(const std::vector<dvec2>& p) {
    double a = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const dvec2 u = p[i], w = p[(i + 1) % p.size()];
        a += u.x * w.y - w.x * u.y;
    }
    return 0.5 * a;
}

TEST(Geometry, HullOfASquareWithInnerAndEdgePointsIsItsFourCornersCounterClockwise) {
    const std::vector<dvec2> pts{{1, 1}, {0, 0}, {2, 0},     {1, 0},
                                 {2, 2}, {0, 2}, {0.5, 1.5}, {0, 0}};
    const std::vector<dvec2> hull = analysis::convex_hull(pts);
    EXPECT_EQ(hull, (std::vector<dvec2>{{0, 0}, {2, 0}, {2, 2}, {0, 2}}));
    EXPECT_GT(signed_area(hull), 0);
}

TEST(Geometry, FewerThanThreeDistinctPointsComeBackSortedWithoutDuplicates) {
    EXPECT_EQ(analysis::convex_hull({{3, 1}, {1, 2}, {3, 1}}),
              (std::vector<dvec2>{{1, 2}, {3, 1}}));
    EXPECT_TRUE(analysis::convex_hull({}).empty());
}

TEST(Geometry, AreaIsTheSameInEitherOrientation) {
    const std::vector<dvec2> triangle{{0, 0}, {4, 0}, {0, 3}};
    EXPECT_DOUBLE_EQ(analysis::polygon_area(triangle), 6.0);
    EXPECT_DOUBLE_EQ(analysis::polygon_area({{0, 0}, {0, 3}, {4, 0}}), 6.0);
    EXPECT_DOUBLE_EQ(analysis::polygon_area({{0, 0}, {2, 0}, {2, 2}, {0, 2}}), 4.0);
}

TEST(Geometry, HullAreaOfPointsOnACircleApproachesPi) {
    std::vector<dvec2> pts;
    for (int i = 0; i < 3600; ++i) {
        const double a = 2 * std::numbers::pi * i / 3600;
        pts.push_back({std::cos(a), std::sin(a)});
        pts.push_back({0.5 * std::cos(a), 0.5 * std::sin(a)});  // inside: not on the hull
    }
    const std::vector<dvec2> hull = analysis::convex_hull(pts);
    EXPECT_EQ(hull.size(), 3600u);
    EXPECT_NEAR(analysis::polygon_area(hull), std::numbers::pi, 1e-5);
}

}  // namespace
}  // namespace phasespace

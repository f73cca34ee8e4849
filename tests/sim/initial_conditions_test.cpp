#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "sim/initial_conditions.h"
#include "test_util.h"

namespace phasespace {
namespace {

TEST(InitialConditions, RingPointsLieOnTheEllipseEvenlySpaced) {
    const auto pts = sim::ring_points(12, {1, 0}, 0.5, 2);
    ASSERT_EQ(pts.size(), 12u);
    for (std::size_t i = 0; i < pts.size(); ++i) {
        const double dq = (pts[i].q - 1) / 0.5, dv = pts[i].v / 2;
        EXPECT_NEAR(dq * dq + dv * dv, 1, 1e-14);
        EXPECT_NEAR(std::atan2(dv, dq), std::remainder(2 * M_PI * i / 12.0, 2 * M_PI), 1e-12);
    }
}

TEST(InitialConditions, DiskPointsFillTheDiskUniformly) {
    const std::size_t n = 4000;
    const auto pts = sim::disk_points(n, {0.5, -1}, 2, 2);
    ASSERT_EQ(pts.size(), n);
    double mean_r2 = 0, mean_q = 0, mean_v = 0;
    std::size_t inner = 0;
    for (const auto& p : pts) {
        const double r2 = ((p.q - 0.5) * (p.q - 0.5) + (p.v + 1) * (p.v + 1)) / 4;
        EXPECT_LE(r2, 1.0);
        mean_r2 += r2 / n, mean_q += p.q / n, mean_v += p.v / n;
        if (r2 <= 0.25) ++inner;  // radius 1/2: a quarter of the area
    }
    EXPECT_NEAR(mean_r2, 0.5, 1e-3);  // uniform in area: E[r^2] = R^2 / 2
    EXPECT_NEAR(mean_q, 0.5, 5e-3);
    EXPECT_NEAR(mean_v, -1, 5e-3);
    EXPECT_NEAR(static_cast<double>(inner) / n, 0.25, 2e-3);
    // deterministic layout
    EXPECT_EQ(sim::disk_points(n, {0.5, -1}, 2, 2)[1234].q, pts[1234].q);
}

TEST(InitialConditions, GridSpansTheBoxCornersIncluded) {
    const auto pts = sim::grid_points(3, 2, {-1, 1, 10, 20});
    ASSERT_EQ(pts.size(), 6u);
    EXPECT_EQ(pts[0].q, -1);
    EXPECT_EQ(pts[0].v, 10);
    EXPECT_EQ(pts[1].q, 0);
    EXPECT_EQ(pts[2].q, 1);
    EXPECT_EQ(pts[5].q, 1);
    EXPECT_EQ(pts[5].v, 20);
}

TEST(InitialConditions, LineIncludesBothEnds) {
    const auto pts = sim::segment_points(5, {0, 0}, {1, -2});
    ASSERT_EQ(pts.size(), 5u);
    EXPECT_EQ(pts[4].q, 1);
    EXPECT_EQ(pts[4].v, -2);
    EXPECT_EQ(pts[2].q, 0.5);
}

TEST(InitialConditions, RandomIsSeededAndInsideTheBox) {
    const auto a = sim::random_points(500, 7, {-1, 3, 0, 0.5});
    const auto b = sim::random_points(500, 7, {-1, 3, 0, 0.5});
    const auto c = sim::random_points(500, 8, {-1, 3, 0, 0.5});
    double mean = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].q, b[i].q);
        EXPECT_EQ(a[i].v, b[i].v);
        EXPECT_GE(a[i].q, -1);
        EXPECT_LT(a[i].q, 3);
        EXPECT_GE(a[i].v, 0);
        EXPECT_LT(a[i].v, 0.5);
        mean += a[i].q / 500;
    }
    EXPECT_NE(a[0].q, c[0].q);
    EXPECT_NEAR(mean, 1, 0.2);
}

TEST(InitialConditions, SpecsParseIntoTheGenerators) {
    EXPECT_EQ(sim::parse_initial_conditions("single", {1, 2}).size(), 1u);
    const auto ring = sim::parse_initial_conditions("ring:8:0.25", {1, 0});
    ASSERT_EQ(ring.size(), 8u);
    EXPECT_DOUBLE_EQ(ring[0].q, 1.25);
    const auto disk = sim::parse_initial_conditions("disk:100:1:3", {0, 0});
    EXPECT_EQ(disk.size(), 100u);
    EXPECT_EQ(sim::parse_initial_conditions("grid:4:5:-1:1:-2:2", {}).size(), 20u);
    EXPECT_EQ(sim::parse_initial_conditions("line:3:0:0:1:1", {}).size(), 3u);
    EXPECT_EQ(sim::parse_initial_conditions("random:9:1:-1:1:-1:1", {}).size(), 9u);
}

TEST(InitialConditions, BadSpecsNameTheProblem) {
    using ::testing::HasSubstr;
    EXPECT_THAT(test::error_of([] { sim::parse_initial_conditions("ring:0:1", {}); }),
                HasSubstr("number of points must be >= 1"));
    EXPECT_THAT(test::error_of([] { sim::parse_initial_conditions("ring:5:-1", {}); }),
                HasSubstr("RADIUS = -1 must be >= 0"));
    EXPECT_THAT(test::error_of([] { sim::parse_initial_conditions("ring:five:1", {}); }),
                HasSubstr("N 'five'"));
    EXPECT_THAT(test::error_of([] { sim::parse_initial_conditions("grid:2:2:1:0:0:1", {}); }),
                HasSubstr("QMIN <= QMAX"));
    EXPECT_THAT(test::error_of([] { sim::parse_initial_conditions("spiral:3", {}); }),
                HasSubstr("unknown kind"));
    EXPECT_THAT(test::error_of([] { sim::parse_initial_conditions("disk:3:nan", {}); }),
                HasSubstr("must be finite"));
}

TEST(ParameterValues, ListsAndRanges) {
    EXPECT_EQ(sim::parse_parameter_values("100", "--k"), (std::vector<double>{100}));
    EXPECT_EQ(sim::parse_parameter_values("1,2.5,4", "--k"), (std::vector<double>{1, 2.5, 4}));
    EXPECT_EQ(sim::parse_parameter_values("lin:0:1:5", "--c"),
              (std::vector<double>{0, 0.25, 0.5, 0.75, 1}));
    const auto g = sim::parse_parameter_values("log:1:1000:4", "--k");
    ASSERT_EQ(g.size(), 4u);
    EXPECT_NEAR(g[1], 10, 1e-12);
    EXPECT_NEAR(g[2], 100, 1e-10);
    EXPECT_THAT(test::error_of([] { sim::parse_parameter_values("1,x", "--m"); }),
                ::testing::HasSubstr("--m '1,x': 'x' is not a number"));
}

TEST(Ensembles, CrossProductOfStatesAndParameters) {
    const sim::Ensemble e = sim::make_ensemble({{1, 0}, {2, 0}}, {1, 2}, {10, 20, 30}, {0});
    ASSERT_EQ(e.size(), 12u);
    // spring index = ((state * |m| + im) * |k| + ik) * |c| + ic
    EXPECT_EQ(e.q[7], 2);
    EXPECT_EQ(e.m[7], 1);
    EXPECT_EQ(e.k[7], 20);
    EXPECT_EQ(e.m[11], 2);
    EXPECT_EQ(e.k[11], 30);
}

}  // namespace
}  // namespace phasespace

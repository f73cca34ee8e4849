// Hulls and areas of phase-space point sets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "analysis/geometry.h"
#include "sim/initial_conditions.h"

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

/// The hull by gift wrapping (Jarvis), O(n h), in the convention of analysis::convex_hull:
/// counter-clockwise from the lowest (x, y), no collinear points; fewer than three distinct
/// points sorted. From each corner the next is the point with every other point on its left,
/// the farthest of those in line.
std::vector<dvec2> gift_wrap(std::vector<dvec2> pts) {
    auto lower = [](dvec2 a, dvec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); };
    std::sort(pts.begin(), pts.end(), lower);
    pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
    if (pts.size() < 3) return pts;
    auto cross = [](dvec2 o, dvec2 a, dvec2 b) {
        return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
    };
    auto dist2 = [](dvec2 a, dvec2 b) {
        return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y);
    };
    std::vector<dvec2> hull;
    dvec2 at = pts[0];
    do {
        hull.push_back(at);
        dvec2 next = at == pts[0] ? pts[1] : pts[0];
        for (const dvec2 r : pts) {
            if (r == at) continue;
            const double c = cross(at, next, r);
            if (c < 0 || (c == 0 && dist2(at, r) > dist2(at, next))) next = r;
        }
        at = next;
    } while (at != pts[0] && hull.size() <= pts.size());
    return hull;
}

/// The hull of `pts` from both overloads, checked against gift wrapping.
void expect_gift_wrap_hull(const std::vector<dvec2>& pts, const char* what) {
    const std::vector<dvec2> expected = gift_wrap(pts);
    const std::vector<dvec2> hull = analysis::convex_hull(pts);
    EXPECT_EQ(hull, expected) << what << ": " << pts.size() << " points";
    std::vector<double> x, y;
    for (const dvec2 p : pts) x.push_back(p.x), y.push_back(p.y);
    EXPECT_EQ(analysis::convex_hull(x, y), expected) << what << " (columns)";
    if (expected.size() >= 3) {
        EXPECT_EQ(analysis::polygon_area(hull), analysis::polygon_area(expected)) << what;
    }
}

TEST(Geometry, HullOfManyRandomPointsIsTheGiftWrappingHull) {
    std::mt19937_64 rng(20);
    std::uniform_real_distribution<double> u(-1, 1);
    std::normal_distribution<double> g(0, 1);
    for (const std::size_t n : {300u, 5000u, 40000u}) {
        std::vector<dvec2> square, gauss, thin, disk;
        for (std::size_t i = 0; i < n; ++i) {
            square.push_back({u(rng), u(rng)});
            gauss.push_back({g(rng), g(rng)});
            // a sheared ellipse with very different q and v scales (a forward Euler disk)
            const double a = u(rng), b = u(rng);
            thin.push_back({1 + 1e-3 * a, 40 * a + 3 * b});
        }
        for (const sim::PhasePoint p : sim::disk_points(n, {1, 0}, 0.25, 0.25))
            disk.push_back({p.q, p.v});
        expect_gift_wrap_hull(square, "square");
        expect_gift_wrap_hull(gauss, "gauss");
        expect_gift_wrap_hull(thin, "thin");
        expect_gift_wrap_hull(disk, "disk");
    }
    // enough states that the extreme points are looked for among every other one only
    std::vector<dvec2> disk;
    for (const sim::PhasePoint p : sim::disk_points(200000, {1, 0}, 0.25, 2.5))
        disk.push_back({p.q, p.v});
    expect_gift_wrap_hull(disk, "disk of 200000");
}

TEST(Geometry, HullOfDegenerateSetsIsTheGiftWrappingHull) {
    std::mt19937_64 rng(21);
    std::uniform_int_distribution<int> pick(-50, 50);
    std::vector<dvec2> line, vertical, equal(1000, dvec2{0.5, -2}), pair, grid, edges, corners;
    for (int i = 0; i < 1000; ++i) {
        const int x = pick(rng);
        line.push_back({x, 2 * x + 1});  // collinear, with duplicates
        vertical.push_back({3, pick(rng)});
        pair.push_back(i % 2 ? dvec2{1, 1} : dvec2{-4, 7});
        // a triangle's edges and inside, on integers (the in-line tests are then exact)
        const int a = pick(rng) + 50, b = pick(rng) + 50;
        if (a + b <= 100) edges.push_back({a, b});
        edges.push_back({a, 0}), edges.push_back({0, b}), edges.push_back({a, 100 - a});
        // a square's corners many times over, and points inside it
        corners.push_back({i % 4 < 2 ? -50 : 50, i % 2 ? -50 : 50});
        corners.push_back({pick(rng), pick(rng)});
    }
    for (int i = -20; i <= 20; ++i)
        for (int j = -20; j <= 20; ++j) grid.push_back({i, 2 * j}), grid.push_back({i, 2 * j});
    std::vector<dvec2> circle;  // every point a corner
    for (int i = 0; i < 2000; ++i) {
        const double a = 2 * std::numbers::pi * i / 2000;
        circle.push_back({std::cos(a), 3 * std::sin(a)});
    }
    expect_gift_wrap_hull(line, "collinear");
    expect_gift_wrap_hull(vertical, "vertical");
    expect_gift_wrap_hull(equal, "all equal");
    expect_gift_wrap_hull(pair, "two points many times");
    expect_gift_wrap_hull({{2, 3}}, "one point");
    expect_gift_wrap_hull({{2, 3}, {-1, 0}}, "two points");
    expect_gift_wrap_hull({{2, 3}, {2, 3}, {2, 3}}, "one point thrice");
    expect_gift_wrap_hull(grid, "grid");
    expect_gift_wrap_hull(edges, "triangle edges");
    expect_gift_wrap_hull(corners, "square corners");
    expect_gift_wrap_hull(circle, "ellipse");
    EXPECT_EQ(analysis::convex_hull(line).size(), 2u);
    EXPECT_EQ(analysis::convex_hull(equal), (std::vector<dvec2>{{0.5, -2}}));
    EXPECT_EQ(analysis::convex_hull(grid).size(), 4u);
    EXPECT_EQ(analysis::convex_hull(circle).size(), 2000u);
}

TEST(Geometry, CornersJustOutsideTheExtremePointsPolygonStayOnTheHull) {
    // a regular 16-gon (its corners the extreme points along 16 even directions) and, a
    // billionth outside the middle of each edge, 16 more corners that no direction picks
    std::vector<dvec2> pts;
    for (int j = 0; j < 16; ++j) {
        const double a = 2 * std::numbers::pi * j / 16, b = a + std::numbers::pi / 16;
        pts.push_back({std::cos(a), std::sin(a)});
        const double out = std::cos(std::numbers::pi / 16) * (1 + 1e-9);
        pts.push_back({out * std::cos(b), out * std::sin(b)});
    }
    std::mt19937_64 rng(22);
    std::uniform_real_distribution<double> u(-0.6, 0.6);
    while (pts.size() < 1000) pts.push_back({u(rng), u(rng)});
    EXPECT_EQ(analysis::convex_hull(pts).size(), 32u);
    expect_gift_wrap_hull(pts, "16-gon and its edges' middles");
}

}  // namespace
}  // namespace phasespace

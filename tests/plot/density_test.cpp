// Density panels: the counts of bin_density against an independent binning of the same points
// (they sum to the points inside the window), the colour levels, and the rendered pixels of
// every non-empty bin in the perceptual map's colour of its level.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "plot/colormap.h"
#include "plot/figure.h"
#include "plot/theme.h"
#include "render/canvas.h"

namespace phasespace::plot {
namespace {

/// A plot rectangle of 100 x 60 px at (10, 20) over [-1, 1] x [-2, 2].
PanelGeometry window() {
    PanelGeometry g;
    g.min = {10, 20};
    g.max = {110, 80};
    g.x = {-1, 1};
    g.y = {-2, 2};
    return g;
}

std::vector<glm::dvec2> random_points(std::size_t n, double spread) {
    std::mt19937_64 rng(20);
    std::uniform_real_distribution<double> q(-spread, spread), v(-2 * spread, 2 * spread);
    std::vector<glm::dvec2> pts;
    for (std::size_t i = 0; i < n; ++i) pts.push_back({q(rng), v(rng)});
    return pts;
}

TEST(Density, CountsSumToThePointsInsideTheWindowAndFallInTheirPixels) {
    Density d;
    d.points = random_points(20000, 1.5);  // about 44 % inside
    d.points.push_back({std::nan(""), 0.0});
    d.points.push_back({0.0, INFINITY});
    const DensityGrid grid = bin_density(d, window(), 1.0f);
    EXPECT_EQ(grid.x0, 10);
    EXPECT_EQ(grid.y0, 20);
    ASSERT_EQ(grid.width, 100);
    ASSERT_EQ(grid.height, 60);
    // independently: a point is inside when -1 <= q < 1 and -2 < v <= 2 (rows go down), in the
    // pixel (floor((q + 1) / 2 * 100), floor((2 - v) / 4 * 60))
    std::vector<std::uint32_t> expected(100 * 60, 0);
    std::uint64_t inside = 0;
    for (const glm::dvec2 p : d.points) {
        if (!(p.x >= -1 && p.x < 1 && p.y > -2 && p.y <= 2)) continue;
        ++inside;
        const int ix = static_cast<int>(std::floor((p.x + 1) / 2 * 100));
        const int iy = static_cast<int>(std::floor((2 - p.y) / 4 * 60));
        ++expected[static_cast<std::size_t>(iy * 100 + ix)];
    }
    EXPECT_GT(inside, 8000u);
    EXPECT_EQ(grid.total, inside);
    std::uint64_t sum = 0;
    for (const std::uint32_t c : grid.counts) sum += c;
    EXPECT_EQ(sum, inside);
    EXPECT_EQ(grid.counts, expected);
    EXPECT_EQ(grid.max_count, *std::max_element(expected.begin(), expected.end()));
}

TEST(Density, ABinIsAnOutputPixelAtEveryScale) {
    Density d;
    d.points = random_points(5000, 1.5);
    const DensityGrid one = bin_density(d, window(), 1.0f);
    const DensityGrid two = bin_density(d, window(), 2.0f);
    EXPECT_EQ(two.width, 200);
    EXPECT_EQ(two.height, 120);
    EXPECT_EQ(two.x0, 20);
    EXPECT_EQ(two.total, one.total);  // the same window
    // each 2 x 2 block of the finer grid holds the points of one coarse bin
    for (int y = 0; y < 60; ++y)
        for (int x = 0; x < 100; ++x) {
            std::uint32_t s = 0;
            for (int dy = 0; dy < 2; ++dy)
                for (int dx = 0; dx < 2; ++dx)
                    s += two.counts[static_cast<std::size_t>((2 * y + dy) * 200 + 2 * x + dx)];
            ASSERT_EQ(s, one.counts[static_cast<std::size_t>(y * 100 + x)]) << x << " " << y;
        }
}

TEST(Density, WorkersHistogramsSumToTheOneWorkerGridWhateverTheSplit) {
    Density d;
    d.points = random_points(30000, 1.5);
    d.points.push_back({std::nan(""), 0.0});
    d.points.push_back({-INFINITY, 0.5});
    const DensityGrid one = bin_density(d, window(), 2.0f);
    std::vector<double> q, v;
    for (const glm::dvec2 p : d.points) q.push_back(p.x), v.push_back(p.y);
    for (std::size_t workers : {1u, 2u, 3u}) {
        DensityBins bins(window(), 2.0f, workers);
        for (int frame = 0; frame < 2; ++frame) {  // reused after clear()
            bins.clear();
            // uneven slices, each worker's through add() (columns) or add_points()
            std::size_t first = 0;
            for (std::size_t w = 0; w < workers; ++w) {
                const std::size_t last = w + 1 == workers ? q.size() : first + 7001 * (w + 1);
                if (w % 2 == 0)
                    bins.add(w, q.data() + first, v.data() + first, last - first);
                else
                    bins.add_points(w, d.points.data() + first, last - first);
                first = last;
            }
            const DensityGrid many = bins.grid();
            EXPECT_EQ(many.counts, one.counts) << workers;
            EXPECT_EQ(many.total, one.total);
            EXPECT_EQ(many.max_count, one.max_count);
            EXPECT_EQ(many.x0, one.x0);
            EXPECT_EQ(many.width, one.width);
        }
    }
}

TEST(Density, TheLevelTableIsTheLevelOfEveryCount) {
    for (const bool log : {true, false}) {
        const std::vector<std::uint16_t> table = density_levels(5000, log);
        ASSERT_EQ(table.size(), 5001u);
        for (std::uint32_t c = 0; c <= 5000; ++c)
            ASSERT_EQ(table[c], density_level(c, 5000, log)) << c;
    }
    EXPECT_TRUE(density_levels(1u << 17, true).empty());
}

TEST(Density, LevelsRunOverTheMapLinearlyOrInLogs) {
    EXPECT_EQ(density_level(0, 100, true), 0);
    EXPECT_EQ(density_level(1, 100, true), 1);      // log 1 / log 100 = 0
    EXPECT_EQ(density_level(100, 100, true), 256);  // the top of the map
    EXPECT_EQ(density_level(1, 1, true), 256);
    EXPECT_EQ(density_level(50, 100, false), 129);  // 1 + round(0.5 * 255)
    EXPECT_EQ(density_level(1, 1000, false), 1);    // 1 + round(0.255)
    EXPECT_LT(density_level(10, 1000, true), density_level(11, 1000, true));
}

TEST(Density, EveryNonEmptyPixelHasTheColourOfItsLevel) {
    render::RenderParams params;
    params.width = 480, params.height = 360;
    render::Canvas canvas(params);
    Figure f;
    Panel p;
    p.x.limits = std::pair{-1.0, 1.0};
    p.y.limits = std::pair{-2.0, 2.0};
    Density d;
    d.points = random_points(3000, 1.2);
    for (int i = 0; i < 40; ++i) d.points.push_back({0.1, 0.2});  // one pixel of 40 or more
    p.density = d;
    p.color_bar = ColorBar{0, 1, "springs per pixel", true};
    f.panels.push_back(p);
    const FigureLayout layout = draw_figure(f, make_theme("light"), canvas, 480, 360);
    const io::Image image = canvas.render();
    const DensityGrid grid = bin_density(d, layout.panels.at(0), 1.0f);
    ASSERT_GE(grid.max_count, 40u);
    // the same figure without springs: what an empty pixel must show (panel, grid lines)
    f.panels[0].density->points.clear();
    draw_figure(f, make_theme("light"), canvas, 480, 360);
    const io::Image empty = canvas.render();
    int checked = 0, unchanged = 0;
    // the rows and columns under the frame are drawn over; the interior is the density's
    for (int y = 2; y < grid.height - 2; ++y)
        for (int x = 2; x < grid.width - 2; ++x) {
            const std::uint32_t c = grid.counts[static_cast<std::size_t>(y * grid.width + x)];
            const io::Rgba8 got = image.get(grid.x0 + x, grid.y0 + y);
            if (c == 0) {
                ASSERT_EQ(got, empty.get(grid.x0 + x, grid.y0 + y)) << x << " " << y;
                ++unchanged;
                continue;
            }
            // the map's colour, each component rounded to the nearest of 255 levels
            const Color want = map_color(make_theme("light"),
                                         (density_level(c, grid.max_count, true) - 1) / 255.0);
            const auto level = [](float v) { return std::lround(v * 255.0f); };
            ASSERT_EQ(got.r, level(want.r)) << x << " " << y;
            ASSERT_EQ(got.g, level(want.g)) << x << " " << y;
            ASSERT_EQ(got.b, level(want.b)) << x << " " << y;
            ASSERT_EQ(got.a, 255) << x << " " << y;
            ++checked;
        }
    EXPECT_GT(checked, 500);
    EXPECT_GT(unchanged, 500);
}

}  // namespace
}  // namespace phasespace::plot

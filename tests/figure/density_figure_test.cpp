// draw = "density" on phase panels: the lecture scene (a disk of springs under the three Euler
// variants, here with 20 000 springs) bins every spring's final state, the counts summing to
// the springs inside the window (counted independently from the final states), and the panel
// keeps the area overlay's note.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "figure_fixture.h"
#include "plot/figure.h"

namespace phasespace {
namespace {

using ::testing::HasSubstr;

class DensityFigure : public test::FigureSuite {};

TEST_F(DensityFigure, EverySpringInsideThePanelIsCountedOnce) {
    const test::Rendered r = render_scene("phase-area-density.toml", {"initial.n=20000"}, true);
    const scene::Scene s =
        scene::load_scene(test::scene_file("phase-area-density.toml"), {"initial.n=20000"});
    const std::vector<sim::BatchRun> runs = figure::simulate_scene(s);
    ASSERT_EQ(r.built.figure.panels.size(), 3u);
    ASSERT_EQ(runs.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
        const plot::Panel& p = r.built.figure.panels[i];
        ASSERT_TRUE(p.density.has_value());
        ASSERT_EQ(p.density->points.size(), 20000u);
        ASSERT_TRUE(p.series.empty());  // no orbits
        ASSERT_TRUE(p.color_bar.has_value());
        EXPECT_TRUE(p.color_bar->log);
        // independently: the final states inside the fixed window, 1 px (in data units) away
        // from its edges, and none in the 1 px band along them
        const plot::PanelGeometry& g = r.layout.panels[i];
        const auto [inside, edge] = test::count_in_window(g, runs[i].final_state);
        ASSERT_EQ(edge, 0u) << i;
        const plot::DensityGrid grid = plot::bin_density(*p.density, g, 1.0f);
        EXPECT_EQ(grid.total, inside)
            << i << ": plot " << g.min.x << "," << g.min.y << " - " << g.max.x << "," << g.max.y
            << ", limits " << g.x.first << " " << g.x.second << ", " << grid.width << " x "
            << grid.height;
        std::uint64_t sum = 0;
        for (const std::uint32_t c : grid.counts) sum += c;
        EXPECT_EQ(sum, inside) << i;
        EXPECT_GT(inside, 19000u) << i;
        ASSERT_FALSE(p.notes.empty());
        EXPECT_THAT(p.notes[0].text, HasSubstr("area \u00d7")) << i;
    }
    // forward Euler spreads the disk over more pixels than backward Euler packs it into
    const auto occupied = [&](std::size_t i) {
        const plot::DensityGrid grid =
            plot::bin_density(*r.built.figure.panels[i].density, r.layout.panels[i], 1.0f);
        return std::count_if(grid.counts.begin(), grid.counts.end(),
                             [](std::uint32_t c) { return c > 0; });
    };
    EXPECT_GT(occupied(0), 2 * occupied(1));
}

TEST_F(DensityFigure, ATimeDensityCountsEverySampleInsideThePanel) {
    // 2000 springs, 30 steps recorded every 3rd: 11 samples each
    const std::vector<std::string> set = {"initial.n=2000", "sim.every=3",
                                          "panel.0.density=\"time\""};
    const test::Rendered r = render_scene("phase-area-density.toml", set, true);
    const scene::Scene s = scene::load_scene(test::scene_file("phase-area-density.toml"), set);
    const std::vector<sim::BatchRun> runs = figure::simulate_scene(s);
    ASSERT_EQ(runs.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
        const plot::Panel& p = r.built.figure.panels[i];
        ASSERT_TRUE(p.density.has_value());
        ASSERT_TRUE(p.color_bar.has_value());
        EXPECT_EQ(p.color_bar->label, "samples per pixel");
        const sim::Trajectory& t = runs[i].trajectory;
        ASSERT_EQ(t.samples(), 11u);
        ASSERT_EQ(p.density->points.size(), 2000u * 11u);
        // independently: the bins are the output pixels [X0, X1) x [Y0, Y1) whose centres lie
        // in the plot rectangle; a sample counts when its pixel position is inside them by a
        // millionth of a pixel, and none may be that close to their edges
        const plot::PanelGeometry& g = r.layout.panels[i];
        const double X0 = std::ceil(g.min.x - 0.5), X1 = std::ceil(g.max.x - 0.5);
        const double Y0 = std::ceil(g.min.y - 0.5), Y1 = std::ceil(g.max.y - 0.5);
        const double w = g.max.x - g.min.x, h = g.max.y - g.min.y, eps = 1e-6;
        std::uint64_t inside = 0, edge = 0;
        for (std::size_t sample = 0; sample < t.samples(); ++sample)
            for (std::size_t k = 0; k < 2000; ++k) {
                const double x =
                    g.min.x + (t.q(k, sample) - g.x.first) / (g.x.second - g.x.first) * w;
                const double y =
                    g.max.y - (t.v(k, sample) - g.y.first) / (g.y.second - g.y.first) * h;
                const bool in = x > X0 + eps && x < X1 - eps && y > Y0 + eps && y < Y1 - eps;
                const bool out = x < X0 - eps || x > X1 + eps || y < Y0 - eps || y > Y1 + eps;
                inside += in;
                edge += !in && !out;
            }
        ASSERT_EQ(edge, 0u) << i;
        const plot::DensityGrid grid = plot::bin_density(*p.density, g, 1.0f);
        EXPECT_EQ(grid.total, inside) << i;
        EXPECT_GT(inside, 5000u) << i;  // forward Euler carries many out
    }
}

}  // namespace
}  // namespace phasespace

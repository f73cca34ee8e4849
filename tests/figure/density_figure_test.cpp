// draw = "density" on phase panels: the lecture scene (a disk of springs under the three Euler
// variants, here with 20 000 springs) bins every spring's final state, the counts summing to
// the springs inside the window (counted independently from the final states), and the panel
// keeps the area overlay's note.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "figure/density_stream.h"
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

// The lecture animation (phase-area-density-animation.toml, here 20 000 springs): at frame
// times, each panel's counts hold every spring, where the scheme's step matrix M takes it
// (the states propagated here from the lecture's equations: the counts' centroid is theirs
// within a pixel), and the note's det M^n is the closed form of n = t / dt steps.
TEST_F(DensityFigure, TheAnimationsFramesHoldTheSpringsWhereTheStepMatrixTakesThem) {
    const scene::Scene s = scene::load_scene(test::scene_file("phase-area-density-animation.toml"),
                                             {"initial.n=20000"});
    ASSERT_TRUE(figure::density_streams(s));
    const double dt = s.sim.dt.front(), w2 = s.model.k.front() / s.model.m.front();
    const std::vector<sim::PhasePoint> start = scene::initial_states(s);
    ASSERT_EQ(start.size(), 20000u);
    render::Canvas& canvas = renderer().canvas_for(s);
    for (const double t : {0.15, 0.3, 0.6}) {
        figure::DensityStream stream(s);
        stream.bin_for(canvas.font(), canvas.scale());
        figure::SceneFigure fig = figure::build_scene_figure(s, stream.until(t));
        stream.put_counts(fig.figure);
        const plot::FigureLayout layout = plot::layout_figure(
            fig.figure, figure::scene_theme(s), canvas.font(), s.figure.width, s.figure.height);
        const long n = std::lround(t / dt);
        const double d = 1 + w2 * dt * dt;  // det M of forward Euler; backward Euler: 1 / d
        ASSERT_EQ(fig.figure.panels.size(), 3u);
        for (std::size_t i = 0; i < 3; ++i) {
            SCOPED_TRACE(std::to_string(t) + " s, panel " + std::to_string(i));
            sim::Ensemble e;
            for (sim::PhasePoint x : start) {
                for (long k = 0; k < n; ++k) {
                    const double q = x.q, v = x.v;
                    if (i == 0) {  // forward Euler
                        x = {q + dt * v, v - dt * w2 * q};
                    } else if (i == 1) {  // backward Euler: (I - dt A) x' = x
                        x = {(q + dt * v) / d, (v - dt * w2 * q) / d};
                    } else {  // symplectic Euler: v by forward, q by backward Euler
                        const double v1 = v - dt * w2 * q;
                        x = {q + dt * v1, v1};
                    }
                }
                e.q.push_back(x.q);
                e.v.push_back(x.v);
            }
            const plot::PanelGeometry& g = layout.panels.at(i);
            const auto [inside, edge] = test::count_in_window(g, e);
            ASSERT_EQ(edge, 0u);
            EXPECT_EQ(inside, 20000u);  // the window holds the whole orbit
            const plot::Panel& p = fig.figure.panels[i];
            ASSERT_TRUE(p.density && p.density->counts);
            const plot::DensityGrid& grid = *p.density->counts;
            EXPECT_EQ(grid.total, inside);
            // the centroid of the counts (pixel centres) against the propagated states'
            double cx = 0, cy = 0, mq = 0, mv = 0;
            for (int y = 0; y < grid.height; ++y)
                for (int x = 0; x < grid.width; ++x) {
                    const double c = grid.counts[static_cast<std::size_t>(y) * grid.width + x];
                    cx += c * (grid.x0 + x + 0.5), cy += c * (grid.y0 + y + 0.5);
                }
            for (std::size_t k = 0; k < e.q.size(); ++k) mq += e.q[k], mv += e.v[k];
            const glm::vec2 want = g.to_pixel({mq / 20000, mv / 20000});
            EXPECT_NEAR(cx / grid.total, want.x, 0.5);
            EXPECT_NEAR(cy / grid.total, want.y, 0.5);
            // the note: det M^n in closed form
            const double det = i == 0 ? std::pow(d, n) : i == 1 ? std::pow(d, -n) : 1.0;
            char text[32];
            std::snprintf(text, sizeof text, "det M^{n} = %.3f", det);
            ASSERT_FALSE(p.notes.empty());
            EXPECT_THAT(p.notes[0].text, HasSubstr(text));
        }
    }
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

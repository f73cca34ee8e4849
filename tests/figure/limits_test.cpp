// A scene's fixed limits are the axes' limits, equal aspect or not; log_y = false is linear on
// a convergence panel too.
#include <gtest/gtest.h>

#include <filesystem>

#include "figure/runs.h"
#include "figure/scene_figure.h"
#include "plot/figure.h"
#include "scene/scene.h"

namespace phasespace {
namespace {

const text::Font& font() {
    static const text::Font f = text::Font::load_default();
    return f;
}

plot::FigureLayout layout_of(const scene::Scene& s, figure::SceneFigure* out = nullptr) {
    figure::SceneFigure fig = figure::build_scene_figure(s, figure::simulate_scene(s));
    const plot::FigureLayout l = plot::layout_figure(fig.figure, figure::scene_theme(s), font(),
                                                     s.figure.width, s.figure.height);
    if (out) *out = std::move(fig);
    return l;
}

TEST(SceneLimits, FixedLimitsOfAPhasePanelAreTheAxesLimits) {
    // m = 1, k = 100 from (1, 0): omega = 10, equal aspect on; the old layout showed y +-29
    const char* kScene = R"(
[figure]
width = 1200
height = 900
[sim]
schemes = ["symplectic-euler"]
steps = 100
[[panel]]
kind = "phase"
y_limits = [-10, 10]
)";
    const scene::Scene s = scene::parse_scene(kScene, "l.toml");
    const plot::FigureLayout l = layout_of(s);
    ASSERT_EQ(l.panels.size(), 1u);
    const plot::PanelGeometry& g = l.panels[0];
    EXPECT_EQ(g.y, (std::pair{-10.0, 10.0}));
    EXPECT_NEAR(g.to_pixel({0, -10}).y, g.max.y, 1e-3);
    EXPECT_NEAR(g.to_pixel({0, 10}).y, g.min.y, 1e-3);
    // the exact orbit is still a circle: one unit of q as long as omega = 10 units of v
    const glm::vec2 o = g.to_pixel({0, 0});
    EXPECT_NEAR(g.to_pixel({1, 0}).x - o.x, o.y - g.to_pixel({0, 10}).y, 0.01);
    // both fixed: both kept
    const scene::Scene both = scene::parse_scene(kScene, "l.toml", {"panel.0.x_limits=[-3, 3]"});
    const plot::PanelGeometry h = layout_of(both).panels[0];
    EXPECT_EQ(h.x, (std::pair{-3.0, 3.0}));
    EXPECT_EQ(h.y, (std::pair{-10.0, 10.0}));
    EXPECT_NEAR(h.to_pixel({-3, 0}).x, h.min.x, 1e-3);
    EXPECT_NEAR(h.to_pixel({3, 0}).x, h.max.x, 1e-3);
    const glm::vec2 ho = h.to_pixel({0, 0});
    EXPECT_NEAR(h.to_pixel({1, 0}).x - ho.x, ho.y - h.to_pixel({0, 10}).y, 0.01);
}

TEST(SceneLimits, ConvergencePanelsHonourLogY) {
    const char* kScene = R"(
[sim]
schemes = ["forward-euler", "heun"]
steps = 1
[[panel]]
kind = "convergence"
convergence_duration = 1.0
convergence_dt = [0.001, 0.02]
convergence_points = 5
)";
    figure::SceneFigure fig;
    const scene::Scene logged = scene::parse_scene(kScene, "c.toml");
    EXPECT_TRUE(logged.panels[0].log_y);  // the default of a convergence panel
    const plot::PanelGeometry lg = layout_of(logged, &fig).panels[0];
    EXPECT_TRUE(fig.figure.panels[0].y.log);
    EXPECT_TRUE(lg.y_log);
    const scene::Scene linear = scene::parse_scene(kScene, "c.toml", {"panel.0.log_y=false"});
    const plot::PanelGeometry lin = layout_of(linear, &fig).panels[0];
    EXPECT_FALSE(fig.figure.panels[0].y.log);
    EXPECT_FALSE(lin.y_log);
    EXPECT_TRUE(fig.figure.panels[0].x.log);  // the time step stays logarithmic
    // a linear axis: equal data steps are equal pixel steps
    const float a = lin.to_pixel({0.01, 0}).y, b = lin.to_pixel({0.01, 0.5}).y,
                c = lin.to_pixel({0.01, 1}).y;
    EXPECT_NEAR(a - b, b - c, 1e-3);
    // an energy panel's default stays linear
    const scene::Scene energy = scene::parse_scene("[[panel]]\nkind = \"energy\"\n", "e.toml");
    EXPECT_FALSE(energy.panels[0].log_y);
}

}  // namespace
}  // namespace phasespace

// Plot geometry: equal aspect, fixed and shared limits, independence of panels.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "plot/figure.h"

namespace phasespace {
namespace {

const text::Font& font() {
    static const text::Font f = text::Font::load_default();
    return f;
}

plot::Panel circle_panel(double radius_q, double radius_v) {
    plot::Panel p;
    plot::Series s;
    for (int i = 0; i <= 100; ++i) {
        const double a = 2 * std::numbers::pi * i / 100;
        s.points.push_back({radius_q * std::cos(a), radius_v * std::sin(a)});
    }
    p.series.push_back(s);
    return p;
}

TEST(Layout, EqualAspectMakesOneUnitOfXAsLongAsAspectUnitsOfY) {
    plot::Figure f;
    f.panels.push_back(circle_panel(1, 10));
    f.panels.back().aspect = 10.0;
    const auto layout = plot::layout_figure(f, plot::make_theme("light"), font(), 1200, 700);
    const auto& g = layout.panels[0];
    const glm::vec2 o = g.to_pixel({0, 0}), qx = g.to_pixel({1, 0}), vy = g.to_pixel({0, 10});
    EXPECT_NEAR(qx.x - o.x, o.y - vy.y, 0.01);  // the orbit q = cos, v = 10 sin is a circle
    // and the data still fits
    EXPECT_LE(g.x.first, -1);
    EXPECT_GE(g.x.second, 1);
    EXPECT_LE(g.y.first, -10);
    EXPECT_GE(g.y.second, 10);
}

TEST(Layout, FixedLimitsAreKeptAndADivergingPanelLeavesTheOthersAlone) {
    plot::Figure f;
    f.panels.push_back(circle_panel(1, 1));
    f.panels.push_back(circle_panel(1e6, 1e6));  // a run that blew up
    f.panels.push_back(circle_panel(1, 1));
    f.panels[2].x.limits = std::pair{-3.0, 3.0};
    const auto layout = plot::layout_figure(f, plot::make_theme("light"), font(), 1500, 600);
    EXPECT_LT(layout.panels[0].x.second, 2);
    EXPECT_GT(layout.panels[1].x.second, 1e5);
    EXPECT_EQ(layout.panels[2].x, (std::pair{-3.0, 3.0}));
    // panels sit side by side, left to right, and do not overlap
    EXPECT_LT(layout.panels[0].max.x, layout.panels[1].min.x);
    EXPECT_LT(layout.panels[1].max.x, layout.panels[2].min.x);
}

TEST(Layout, SharedAxesUseTheUnionOfTheLimits) {
    plot::Figure f;
    f.panels.push_back(circle_panel(1, 1));
    f.panels.push_back(circle_panel(4, 1));
    f.share_x = true;
    const auto layout = plot::layout_figure(f, plot::make_theme("light"), font(), 1500, 600);
    EXPECT_EQ(layout.panels[0].x, layout.panels[1].x);
    EXPECT_LE(layout.panels[0].x.first, -4);
    EXPECT_NE(layout.panels[0].y, std::pair(layout.panels[0].x));
}

TEST(Layout, LogAxesMapDecadesEvenly) {
    plot::Figure f;
    plot::Panel p;
    p.x.log = p.y.log = true;
    p.x.limits = std::pair{1e-3, 1e-1};
    p.y.limits = std::pair{1e-8, 1.0};
    f.panels.push_back(p);
    const auto g = plot::layout_figure(f, plot::make_theme("light"), font(), 800, 800).panels[0];
    const float a = g.to_pixel({1e-3, 1}).x, b = g.to_pixel({1e-2, 1}).x,
                c = g.to_pixel({1e-1, 1}).x;
    EXPECT_NEAR(b - a, c - b, 0.01);
    EXPECT_NEAR(g.to_pixel({1e-2, 1e-8}).y, g.max.y, 0.01);
    EXPECT_NEAR(g.to_pixel({1e-2, 1.0}).y, g.min.y, 0.01);
}

}  // namespace
}  // namespace phasespace

// Plot geometry: equal aspect, fixed and shared limits, independence of panels.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <tuple>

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

TEST(Layout, ExactLimitsWinOverEqualAspect) {
    // the orbit q = cos, v = 10 sin with aspect 10 (omega), y fixed to [-10, 10] by the user:
    // the old layout widened y (to about +-29 for the lecture spring) in a tall panel
    const plot::Theme theme = plot::make_theme("light");
    for (const auto& [both, width, height] :
         {std::tuple{false, 1600, 600}, std::tuple{true, 1600, 600}, std::tuple{false, 700, 900},
          std::tuple{true, 700, 900}}) {
        plot::Figure f;
        f.panels.push_back(circle_panel(1, 10));
        plot::Panel& p = f.panels.back();
        p.aspect = 10.0;
        p.y.limits = std::pair{-10.0, 10.0};
        p.y.exact = true;
        if (both) p.x.limits = std::pair{-2.0, 2.0}, p.x.exact = true;
        const plot::FigureLayout layout = plot::layout_figure(f, theme, font(), width, height);
        const auto& g = layout.panels[0];
        EXPECT_EQ(g.y, (std::pair{-10.0, 10.0})) << both << " " << width;
        // the mapped range is the given one: -10 at the bottom edge, 10 at the top
        EXPECT_NEAR(g.to_pixel({0, -10}).y, g.max.y, 1e-3) << both << " " << width;
        EXPECT_NEAR(g.to_pixel({0, 10}).y, g.min.y, 1e-3) << both << " " << width;
        if (both) {
            EXPECT_EQ(g.x, (std::pair{-2.0, 2.0}));
            EXPECT_NEAR(g.to_pixel({-2, 0}).x, g.min.x, 1e-3);
            EXPECT_NEAR(g.to_pixel({2, 0}).x, g.max.x, 1e-3);
        }
        // and equal aspect still holds: one unit of q as long as 10 units of v
        const glm::vec2 o = g.to_pixel({0, 0}), qx = g.to_pixel({1, 0}), vy = g.to_pixel({0, 10});
        EXPECT_NEAR(qx.x - o.x, o.y - vy.y, 0.01) << both << " " << width;
        // in a wide panel the free axis (x) is widened; both fixed, the plot rectangle is
        // narrowed to a 2 : 1 box (4 units of q, 20 / 10 units of v); in a tall panel (the old
        // layout widened y there) the rectangle is narrowed vertically
        if (both) {
            EXPECT_NEAR((g.max.x - g.min.x) / (g.max.y - g.min.y), 2.0, 1e-3);
        } else if (width > height) {
            EXPECT_LT(g.x.first, -1.5);
        }
    }
    // fixed x that leaves too little room for the free y: y keeps its data, the box narrows
    plot::Figure f;
    f.panels.push_back(circle_panel(1, 10));
    f.panels[0].aspect = 10.0;
    f.panels[0].x.limits = std::pair{-1.1, 1.1};
    f.panels[0].x.exact = true;
    const auto g = plot::layout_figure(f, theme, font(), 1600, 600).panels[0];
    EXPECT_EQ(g.x, (std::pair{-1.1, 1.1}));
    EXPECT_LE(g.y.first, -10);
    EXPECT_GE(g.y.second, 10);
    const glm::vec2 o = g.to_pixel({0, 0}), qx = g.to_pixel({1, 0}), vy = g.to_pixel({0, 10});
    EXPECT_NEAR(qx.x - o.x, o.y - vy.y, 0.01);
}

}  // namespace
}  // namespace phasespace

// draw_figure's placement of legends and notes, measured on rendered pixels.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "plot/figure.h"
#include "plot/theme.h"
#include "render/canvas.h"

namespace phasespace::plot {
namespace {

constexpr int size = 600;

/// A panel on [0, 1] x [0, 1] with a legend whose one entry is `series`.
Panel panel_with(Series series) {
    Panel p;
    p.x.limits = std::pair{0.0, 1.0};
    p.y.limits = std::pair{0.0, 1.0};
    series.label = "series";
    p.series.push_back(std::move(series));
    return p;
}

/// A red zigzag filling [x0, x1] x [y0, y1] (data units) densely.
Series zigzag(double x0, double x1, double y0, double y1) {
    Series s;
    s.color = {0.9f, 0.1f, 0.1f, 1};
    for (int i = 0; i <= 200; ++i) {
        s.points.push_back({x0 + (x1 - x0) * i / 200.0, i % 2 ? y1 : y0});
    }
    return s;
}

struct Drawn {
    io::Image image;
    PanelGeometry panel;
    text::Font font;
};

Drawn draw(const Panel& p) {
    render::RenderParams params;
    params.width = params.height = size;
    render::Canvas canvas(params);
    Figure f;
    f.panels.push_back(p);
    const FigureLayout layout = draw_figure(f, make_theme("light"), canvas, size, size);
    return {canvas.render(), layout.panels.at(0), canvas.font()};
}

/// Pixels of the theme's (dark) text colour in the quadrant of the plot rectangle.
int dark_pixels(const Drawn& d, bool right, bool top) {
    const glm::vec2 mid = 0.5f * (d.panel.min + d.panel.max);
    int n = 0;
    for (int y = static_cast<int>(top ? d.panel.min.y : mid.y) + 2;
         y < static_cast<int>(top ? mid.y : d.panel.max.y) - 2; ++y) {
        for (int x = static_cast<int>(right ? mid.x : d.panel.min.x) + 2;
             x < static_cast<int>(right ? d.panel.max.x : mid.x) - 2; ++x) {
            const io::Rgba8 c = d.image.get(x, y);
            n += c.r < 90 && c.g < 90 && c.b < 90;
        }
    }
    return n;
}

TEST(DrawFigure, TheLegendStaysInItsCornerWhenItHidesNothingThere) {
    const Drawn d = draw(panel_with(zigzag(0.05, 0.45, 0.05, 0.45)));  // bottom left
    EXPECT_GT(dark_pixels(d, true, true), 30);                         // the label "series"
    EXPECT_EQ(dark_pixels(d, false, true), 0);
    EXPECT_EQ(dark_pixels(d, true, false), 0);
}

TEST(DrawFigure, TheLegendMovesToACornerWhereItHidesFewerCurvePoints) {
    // Curves fill the top right, where the legend would go, and the bottom: top left is free.
    Panel p = panel_with(zigzag(0.6, 1.0, 0.5, 1.0));
    Series bottom = zigzag(0.0, 1.0, 0.0, 0.4);
    p.series.push_back(bottom);
    const Drawn d = draw(p);
    EXPECT_GT(dark_pixels(d, false, true), 30);
    EXPECT_EQ(dark_pixels(d, true, true), 0);
}

TEST(DrawFigure, ANoteHasABoxOfTheLegendFillOverTheCurvesUnderIt) {
    Panel p = panel_with(zigzag(0.0, 1.0, 0.0, 1.0));
    p.legend = false;
    Note note;
    note.text = "a note";
    note.at = {0.5, 0.5};
    note.halign = text::HAlign::center;
    note.valign = text::VAlign::middle;
    note.size = 40;  // its box reaches 10 px past the ink
    p.notes.push_back(note);
    const Drawn d = draw(p);
    const glm::vec2 at = 0.5f * (d.panel.min + d.panel.max);
    const text::TextBox ink = d.font.measure(
        note.text, at,
        {.size_px = 40, .halign = text::HAlign::center, .valign = text::VAlign::middle});
    // Left of the ink, inside the box: the light fill (85% white over red), not red; further
    // left, outside the box, the red zigzag.
    int light = 0, red = 0;
    for (int y = static_cast<int>(at.y) - 3; y <= static_cast<int>(at.y) + 3; ++y) {
        const io::Rgba8 inside = d.image.get(static_cast<int>(ink.min.x) - 5, y);
        light += inside.g > 180 && inside.b > 180;
        const io::Rgba8 outside = d.image.get(static_cast<int>(ink.min.x) - 30, y);
        red += outside.r > 150 && outside.g < 120;
    }
    EXPECT_EQ(light, 7);
    EXPECT_GT(red, 0);
}

}  // namespace
}  // namespace phasespace::plot

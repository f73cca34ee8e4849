// The stability figures' pixels: shaded regions where |R(z)| <= 1 and nowhere else, the new
// omega dt sweeps and the eigenvalue tracks, measured on the rendered images.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <complex>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "figure/render.h"
#include "figure/runs.h"
#include "figure/scene_figure.h"
#include "figure/schemes.h"
#include "figure_fixture.h"
#include "scene/scene.h"

namespace phasespace {
namespace {

using test::scene_file;

using test::Rendered;

/// Renders and also builds the figure (its panels' series, notes and legends).
class StabilityFigures : public test::FigureSuite {
  protected:
    static Rendered render_scene(const char* name, const std::vector<std::string>& sets = {}) {
        return FigureSuite::render_scene(name, sets, true);
    }
};

int distance(io::Rgba8 p, plot::Color c) {
    auto ch = [](float v) { return static_cast<int>(std::lround(v * 255)); };
    return std::abs(p.r - ch(c.r)) + std::abs(p.g - ch(c.g)) + std::abs(p.b - ch(c.b));
}

/// `c` at alpha `a` over the opaque `bg`.
plot::Color over(plot::Color c, float a, plot::Color bg) {
    return {c.r * a + bg.r * (1 - a), c.g * a + bg.g * (1 - a), c.b * a + bg.b * (1 - a), 1};
}

io::Rgba8 pixel_at(const Rendered& r, std::size_t panel, glm::dvec2 data) {
    const glm::vec2 px = r.layout.panels[panel].to_pixel(data);
    return r.image.get(static_cast<int>(px.x), static_cast<int>(px.y));
}

/// z, or its mirror image in the real axis when z lies near the panel's "stable" label.
glm::dvec2 off_label(const Rendered& r, std::size_t panel, glm::dvec2 z) {
    for (const auto& n : r.built.figure.panels[panel].notes)
        if (n.in_data && std::hypot(n.at.x - z.x, n.at.y - z.y) < 0.8) return {z.x, -z.y};
    return z;
}

TEST_F(StabilityFigures, RegionsAreShadedWhereStableOnly) {
    const Rendered r = render_scene("stability.toml");
    ASSERT_EQ(r.layout.panels.size(), 6u);
    const plot::Theme theme = plot::make_theme("light");
    // RK4 (panel 3): z = -1 is inside its region (|R(-1)| = 0.375), z = -3 is outside
    const plot::Color rk4 = over(figure::scheme_color("rk4"), 0.26f, theme.panel);
    // (a point off the axes, grid lines and labels: z = -1 + 0.37i, -3 + 0.37i)
    EXPECT_LE(distance(pixel_at(r, 3, off_label(r, 3, {-1, 0.37})), rk4), 12);
    EXPECT_LE(distance(pixel_at(r, 3, off_label(r, 3, {-3, 0.37})), theme.panel), 12);
    // backward Euler (panel 4) is stable outside |z - 1| = 1: not at z = 1, yes at z = -1 and
    // z = 2.3 (the whole circle is in the window)
    const plot::Color be = over(figure::scheme_color("backward-euler"), 0.26f, theme.panel);
    EXPECT_LE(distance(pixel_at(r, 4, off_label(r, 4, {1, 0.37})), theme.panel), 12);
    EXPECT_LE(distance(pixel_at(r, 4, off_label(r, 4, {-1, 0.37})), be), 12);
    EXPECT_LE(distance(pixel_at(r, 4, off_label(r, 4, {2.3, 0.37})), be), 12);
    EXPECT_GE(r.layout.panels[4].x.second, 2.0);
    // forward Euler (panel 0): the disc |1 + z| <= 1
    const plot::Color fe = over(figure::scheme_color("forward-euler"), 0.26f, theme.panel);
    EXPECT_LE(distance(pixel_at(r, 0, off_label(r, 0, {-1.5, 0.37})), fe), 12);
    EXPECT_LE(distance(pixel_at(r, 0, off_label(r, 0, {-2.5, 0.37})), theme.panel), 12);
}

TEST_F(StabilityFigures, Rk4sWholeRegionIsInItsWindowWithModestMarginsAndItsLegendBelow) {
    const Rendered r = render_scene("stability.toml");
    const plot::PanelGeometry& g = r.layout.panels[3];
    // the region's extent from an independent computation: |R(z)| = 1 for RK4's
    // R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24, rays from z = -1 (inside: |R(-1)| = 0.375)
    double re_lo = 0, re_hi = -10, im_hi = 0;
    for (int i = 0; i < 3600; ++i) {
        const double a = 2 * std::numbers::pi * i / 3600;
        double lo = 0, hi = 4;  // along the ray, |R| crosses 1 once (star-shaped from -1)
        for (int k = 0; k < 60; ++k) {
            const double mid = 0.5 * (lo + hi);
            const std::complex<double> z = std::complex<double>(-1, 0) + std::polar(mid, a);
            const std::complex<double> R =
                1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0;
            (std::abs(R) <= 1 ? lo : hi) = mid;
        }
        const std::complex<double> z = std::complex<double>(-1, 0) + std::polar(lo, a);
        re_lo = std::min(re_lo, z.real()), re_hi = std::max(re_hi, z.real());
        im_hi = std::max(im_hi, std::abs(z.imag()));
    }
    // beyond the imaginary-axis limit 2 sqrt 2: the region's lobes reach into Re z > 0
    EXPECT_GT(im_hi, 2 * std::sqrt(2.0));
    EXPECT_LT(im_hi, 3.0);
    EXPECT_NEAR(re_lo, -2.785, 0.01);  // the real-axis limit
    // the whole region inside the window, with a margin of at least 5 % of the span
    const double wx = g.x.second - g.x.first, wy = g.y.second - g.y.first;
    EXPECT_LE(g.x.first, re_lo - 0.05 * wx);
    EXPECT_GE(g.x.second, re_hi + 0.05 * wx);
    EXPECT_LE(g.y.first, -im_hi - 0.05 * wy);
    EXPECT_GE(g.y.second, im_hi + 0.05 * wy);
    // modest: the region spans most of the window's height
    EXPECT_GE(2 * im_hi / wy, 0.7) << g.y.first << " .. " << g.y.second;
    // every corner of the window holds part of the region or the diamonds: the legend below
    EXPECT_TRUE(g.legend_outside);
    bool found = false;
    for (const plot::LaidText& t : r.layout.texts) {
        if (t.kind != plot::LaidText::Kind::legend || t.panel != 3 || !t.text.empty()) continue;
        found = true;
        EXPECT_GT(t.box.min.y, g.max.y);  // below the plot (and its axis label)
        EXPECT_LE(t.box.max.y, static_cast<float>(r.image.height()));
    }
    EXPECT_TRUE(found);
}

TEST_F(StabilityFigures, CoincidentSchemesShareOneLegendEntryAndPartitionedOnesAreLeftOut) {
    const Rendered r = render_scene("stability.toml", {"panel.1.schemes=[\"heun\", "
                                                       "\"midpoint\", \"ralston\", "
                                                       "\"symplectic-euler\"]"});
    std::vector<std::string> labels;
    for (const auto& s : r.built.figure.panels[1].series)
        if (!s.label.empty()) labels.push_back(s.label);
    EXPECT_EQ(labels, (std::vector<std::string>{"Heun (RK2) = Explicit midpoint = Ralston"}));
    bool noted = false;
    for (const auto& n : r.built.figure.panels[1].notes)
        noted |= n.text.find("not drawn") != std::string::npos &&
                 n.text.find("Symplectic Euler") != std::string::npos;
    EXPECT_TRUE(noted);
    int stable_notes = 0;
    for (const auto& n : r.built.figure.panels[1].notes) stable_notes += n.text == "stable";
    EXPECT_EQ(stable_notes, 1);
}

TEST_F(StabilityFigures, SweepMarksComputedLimitsAndCrossesOneAtThem) {
    const Rendered r = render_scene("stability-sweep.toml");
    ASSERT_EQ(r.layout.panels.size(), 2u);
    const plot::Panel& radius = r.built.figure.panels[0];
    // the symplectic Euler curve: spectral radius 1 up to omega dt = 2, above 1 beyond
    const std::string se_title = figure::scheme_title("symplectic-euler");
    const plot::Series* se = nullptr;
    for (const auto& s : radius.series)
        if (s.label.rfind(se_title, 0) == 0) se = &s;
    ASSERT_NE(se, nullptr);
    // coincident with its twin and Verlet (same eigenvalues): one entry, the limit computed
    EXPECT_THAT(se->label, ::testing::HasSubstr("= Velocity Verlet"));
    EXPECT_THAT(se->label, ::testing::HasSubstr("t < 2"));
    for (const auto& pt : se->points) {
        if (pt.x > 0.05 && pt.x < 1.99) {
            EXPECT_NEAR(pt.y, 1.0, 1e-12) << pt.x;
        }
        if (pt.x > 2.01) {
            EXPECT_GT(pt.y, 1.0) << pt.x;
        }
    }
    // the diamonds: at (limit, 1); RK4's at 2 sqrt 2
    bool rk4_marked = false;
    for (const auto& m : radius.markers)
        for (const auto& pt : m.points)
            rk4_marked |= std::abs(pt.x - 2 * std::sqrt(2.0)) < 1e-6 && pt.y == 1.0;
    EXPECT_TRUE(rk4_marked);
    // in the image: RK4's colour (its diamond) at (2 sqrt 2, 1), none at (2.6, 1) (below its
    // limit the RK4 curve is under 1 there: radius 0.6)
    auto best_near = [&](glm::dvec2 z, plot::Color c) {
        const glm::vec2 px = r.layout.panels[0].to_pixel(z);
        int best = 1 << 30;
        for (int dy = -3; dy <= 3; ++dy)
            for (int dx = -3; dx <= 3; ++dx)
                best = std::min(best, distance(r.image.get(static_cast<int>(px.x) + dx,
                                                           static_cast<int>(px.y) + dy),
                                               c));
        return best;
    };
    EXPECT_LE(best_near({2 * std::sqrt(2.0), 1.0}, figure::scheme_color("rk4")), 30);
    EXPECT_GT(best_near({2.6, 1.0}, figure::scheme_color("rk4")), 30);
    // the period-error panel: symplectic Euler at omega dt = 1 is 3 / pi - 1
    const plot::Panel& period = r.built.figure.panels[1];
    bool found = false;
    for (const auto& s : period.series)
        for (const auto& pt : s.points)
            if (s.color.r == figure::scheme_color("symplectic-euler").r &&
                std::abs(pt.x - 1.0) < 1e-12) {
                EXPECT_NEAR(pt.y, 3 / std::numbers::pi - 1, 1e-12);
                found = true;
            }
    EXPECT_TRUE(found);
}

TEST_F(StabilityFigures, EigenvaluesStayOnTheCircleUntilTheCollisionAtMinusOne) {
    const Rendered r = render_scene("eigenvalues.toml");
    ASSERT_EQ(r.layout.panels.size(), 1u);
    const plot::Panel& p = r.built.figure.panels[0];
    // a cross at -1 for symplectic Euler, and the note saying where
    bool cross = false;
    for (const auto& m : p.markers)
        if (m.style.shape == render::MarkerShape::cross)
            for (const auto& pt : m.points) cross |= std::abs(pt.x + 1) < 1e-6 && pt.y == 0;
    EXPECT_TRUE(cross);
    bool note = false;
    for (const auto& n : p.notes) note |= n.text.find("= 2.0000") != std::string::npos;
    EXPECT_TRUE(note);
    // pixels: the symplectic Euler colour on the unit circle at angle 60 degrees (omega dt = 1),
    // forward Euler's outside it at 1 + i (omega dt = 1: lambda = 1 +- i)
    auto near_any = [&](glm::dvec2 z, const char* scheme) {
        const glm::vec2 c = r.layout.panels[0].to_pixel(z);
        int best = 1 << 30;
        for (int dy = -2; dy <= 2; ++dy)
            for (int dx = -2; dx <= 2; ++dx)
                best = std::min(best, distance(r.image.get(static_cast<int>(c.x) + dx,
                                                           static_cast<int>(c.y) + dy),
                                               figure::scheme_color(scheme)));
        return best;
    };
    EXPECT_LE(near_any({0.5, std::sqrt(3.0) / 2}, "symplectic-euler"), 40);
    EXPECT_LE(near_any({1.0, 1.0}, "forward-euler"), 40);
    EXPECT_GT(near_any({-0.5, 1.2}, "forward-euler"), 40);  // nowhere near its track
}

}  // namespace
}  // namespace phasespace

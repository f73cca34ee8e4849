// Facts measured on rendered lecture figures: the pixels, not only "a file exists".
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "analysis/energy.h"
#include "analysis/geometry.h"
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

class LectureFigures : public test::FigureSuite {};

bool near_color(io::Rgba8 p, plot::Color c, int tolerance = 40) {
    auto ch = [](float v) { return static_cast<int>(std::lround(v * 255)); };
    return std::abs(p.r - ch(c.r)) + std::abs(p.g - ch(c.g)) + std::abs(p.b - ch(c.b)) <=
               tolerance &&
           p.a == 255;
}

/// Pixels of the panel's plot rectangle close to `color`.
std::vector<glm::vec2> pixels_of(const Rendered& r, std::size_t panel, plot::Color color) {
    const auto& g = r.layout.panels[panel];
    std::vector<glm::vec2> out;
    for (int y = static_cast<int>(g.min.y) + 3; y < static_cast<int>(g.max.y) - 3; ++y)
        for (int x = static_cast<int>(g.min.x) + 3; x < static_cast<int>(g.max.x) - 3; ++x)
            if (near_color(r.image.get(x, y), color)) out.push_back({x + 0.5f, y + 0.5f});
    return out;
}

/// Distance in pixels from the origin of the panel's data, with the exact orbit of the
/// default spring (q amplitude 1, v amplitude 10) mapped to the unit circle.
double exact_radius_units(const plot::PanelGeometry& g, glm::vec2 px) {
    const glm::vec2 o = g.to_pixel({0, 0});
    const float sx = g.to_pixel({1, 0}).x - o.x, sy = o.y - g.to_pixel({0, 10}).y;
    return std::hypot((px.x - o.x) / sx, (px.y - o.y) / sy);
}

TEST_F(LectureFigures, FiveSchemesOrbitsSpiralTheWayTheLectureSays) {
    // without markers and arrows, whose ink would not lie on the orbits
    const Rendered r = render_scene("five-schemes.toml", {"panel.0.overlays=[\"exact\"]"});
    ASSERT_EQ(r.layout.panels.size(), 5u);  // forward Euler, Heun, RK4, backward Euler, SE
    const auto& g = r.layout.panels;
    const float px_per_unit = g[0].to_pixel({1, 0}).x - g[0].to_pixel({0, 0}).x;
    ASSERT_GT(px_per_unit, 50);
    const double tol = 3.0 / px_per_unit;  // line half-width and antialiasing, in orbit units

    auto radii = [&](std::size_t panel, const char* scheme) {
        std::vector<double> out;
        for (glm::vec2 p : pixels_of(r, panel, figure::scheme_color(scheme)))
            out.push_back(exact_radius_units(g[panel], p));
        std::sort(out.begin(), out.end());
        return out;
    };
    const auto fe = radii(0, "forward-euler");
    const auto be = radii(3, "backward-euler");
    const auto se = radii(4, "symplectic-euler");
    ASSERT_GT(fe.size(), 200u);
    ASSERT_GT(be.size(), 200u);
    ASSERT_GT(se.size(), 200u);
    // forward Euler's outermost pixels lie well outside the exact circle (radius 1)
    EXPECT_GT(fe.back(), 1.3);
    // backward Euler's lie inside it (it starts on it), and most of its ink is far inside
    EXPECT_LT(be.back(), 1 + tol);
    EXPECT_LT(be[be.size() / 2], 0.8);
    // symplectic Euler stays on its ellipse x^2 + y^2 - dt omega x y = 1 (x = q, y = v/omega),
    // whose radii are 1/sqrt(1 +- dt omega / 2) = 0.976 and 1.026 at dt omega = 0.1
    EXPECT_GT(se.front(), 1 / std::sqrt(1.05) - tol);
    EXPECT_LT(se.back(), 1 / std::sqrt(0.95) + tol);
    EXPECT_LT(se.front(), 0.99);  // and it is not the circle: it reaches inside and outside
    EXPECT_GT(se.back(), 1.01);
}

TEST_F(LectureFigures, SymplecticEulerStaysOnItsConservedEllipse) {
    // the orbit alone: no overlay or legend whose ink has the scheme's colour
    // drawn with lines: the chords between iterates are what this test checks
    const Rendered r =
        render_scene("symplectic-ellipse.toml",
                     {"panel.0.overlays=[]", "panel.0.legend=false", "panel.0.draw=\"lines\""});
    ASSERT_EQ(r.layout.panels.size(), 1u);
    const auto& g = r.layout.panels[0];
    const scene::Scene s = scene::load_scene(scene_file("symplectic-ellipse.toml"));
    const double m = s.model.m[0], k = s.model.k[0], dt = s.sim.dt[0];
    const double e0 = analysis::symplectic_euler_modified_energy(m, k, dt, 1, 0);
    const float px_per_q = g.to_pixel({1, 0}).x - g.to_pixel({0, 0}).x;
    std::size_t on = 0, total = 0;
    // Symplectic Euler's steps are corners on the conserved ellipse joined by straight
    // segments (a chord), so test its vertices: the orbit's pixels nearest each step's state.
    const auto pix = pixels_of(r, 0, figure::scheme_color("symplectic-euler"));
    ASSERT_GT(pix.size(), 500u);
    double q = 1, v = 0;
    for (int n = 0; n < 40; ++n) {
        const double v1 = v - dt * k / m * q;
        q = q + dt * v1;
        v = v1;
        EXPECT_NEAR(analysis::symplectic_euler_modified_energy(m, k, dt, q, v), e0, 1e-12);
        const glm::vec2 at = g.to_pixel({q, v});
        float best = 1e9f;
        for (glm::vec2 p : pix) best = std::min(best, std::hypot(p.x - at.x, p.y - at.y));
        ++total;
        if (best < 3) ++on;
    }
    EXPECT_EQ(on, total);  // every step's state is drawn where the ellipse says
    // The chords between them lie inside the (convex) ellipse: no ink outside it, beyond the
    // line's half width. In pixels: the level E(q, v) = e0 scaled by (1 + 3 px / radius)^2.
    const double slack = std::pow(1 + 3.0 / px_per_q, 2);
    const glm::vec2 o = g.to_pixel({0, 0});
    const float px_per_v = o.y - g.to_pixel({0, 1}).y;
    std::size_t outside = 0;
    for (glm::vec2 p : pix) {
        const double pq = (p.x - o.x) / px_per_q, pv = (o.y - p.y) / px_per_v;
        outside += analysis::symplectic_euler_modified_energy(m, k, dt, pq, pv) > e0 * slack;
    }
    EXPECT_EQ(outside, 0u);
    // and the vertices are not on the exact circle: ink reaches beyond it in (q, v/omega),
    // towards the ellipse's long semi-axis 1/sqrt(1 - omega dt/2) (1.24 at omega dt = 0.7)
    const double long_axis = 1 / std::sqrt(1 - std::sqrt(k / m) * dt / 2);
    double widest = 0;
    for (glm::vec2 p : pix) {
        widest = std::max(widest, static_cast<double>(std::hypot((p.x - o.x) / px_per_q,
                                                                 (o.y - p.y) / px_per_v / 10)));
    }
    EXPECT_GT(widest, 1 + 0.8 * (long_axis - 1));
}

TEST_F(LectureFigures, TitlesLabelsAndLegendAreWhereTheLayoutSays) {
    const Rendered r = render_scene("symplectic-ellipse.toml");
    const auto& g = r.layout.panels[0];
    auto dark_pixels = [&](int x0, int y0, int x1, int y1) {
        int n = 0;
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
                const io::Rgba8 p = r.image.get(x, y);
                if (p.r < 90 && p.g < 90 && p.b < 90) ++n;
            }
        return n;
    };
    // the figure title in the top band, nothing dark in the empty corner to its right
    EXPECT_GT(dark_pixels(0, 0, r.image.width() / 2, static_cast<int>(g.min.y) - 40), 500);
    // x label below the plot, y label left of it (tick labels are grey, not dark)
    EXPECT_GT(dark_pixels(static_cast<int>(g.min.x), static_cast<int>(g.max.y) + 30,
                          static_cast<int>(g.max.x), r.image.height()),
              200);
    EXPECT_GT(dark_pixels(0, static_cast<int>(g.min.y), static_cast<int>(g.min.x) - 40,
                          static_cast<int>(g.max.y)),
              200);
    // legend top-right inside the plot: the scheme's colour sample and dark text
    const int lx0 = static_cast<int>(g.max.x) - 300, ly1 = static_cast<int>(g.min.y) + 140;
    int legend_colour = 0;
    for (int y = static_cast<int>(g.min.y); y < ly1; ++y)
        for (int x = lx0; x < static_cast<int>(g.max.x); ++x)
            legend_colour +=
                near_color(r.image.get(x, y), figure::scheme_color("symplectic-euler"));
    EXPECT_GT(legend_colour, 40);
    EXPECT_GT(dark_pixels(lx0, static_cast<int>(g.min.y), static_cast<int>(g.max.x), ly1), 300);
}

TEST_F(LectureFigures, PhaseAreaGrowsShrinksAndStays) {
    const scene::Scene s = scene::load_scene(scene_file("phase-area.toml"));
    const auto runs = figure::simulate_scene(s);
    ASSERT_EQ(runs.size(), 3u);
    const double expected[] = {std::pow(1.04, 30), std::pow(1 / 1.04, 30), 1.0};
    for (std::size_t i = 0; i < 3; ++i) {
        const auto& t = runs[i].trajectory;
        std::vector<glm::dvec2> a, b;
        for (std::size_t k = 0; k < t.springs(); ++k) {
            a.push_back({t.q(k, 0), t.v(k, 0)});
            b.push_back({t.q(k, t.samples() - 1), t.v(k, t.samples() - 1)});
        }
        const double ratio = analysis::polygon_area(analysis::convex_hull(b)) /
                             analysis::polygon_area(analysis::convex_hull(a));
        EXPECT_NEAR(ratio, expected[i], 1e-9 * expected[i]) << runs[i].spec.scheme->info().name;
    }
}

TEST_F(LectureFigures, PhaseAreaDensityPrintsTheClosedFormsAreaRatioAndDetMn) {
    // the million-spring still at 20000 springs (the hulls' filter path): each panel's note, the
    // measured hull area ratio and det M^n, against the closed forms of det M for the linear
    // spring: forward Euler 1 + (omega dt)^2, backward Euler 1 / (1 + (omega dt)^2),
    // symplectic Euler 1, over the 0.6 s / 0.02 s = 30 steps
    const scene::Scene s =
        scene::load_scene(scene_file("phase-area-density.toml"), {"initial.n=20000"});
    const auto runs = figure::simulate_scene(s);
    const figure::SceneFigure f = figure::build_scene_figure(s, runs);
    ASSERT_EQ(runs.size(), 3u);
    ASSERT_EQ(f.figure.panels.size(), 3u);
    const sim::Ensemble& e = runs[0].final_state;
    const double w2dt2 = e.k[0] / e.m[0] * 0.02 * 0.02;
    const double det[] = {1 + w2dt2, 1 / (1 + w2dt2), 1.0};
    for (std::size_t i = 0; i < 3; ++i) {
        const double ratio = std::pow(det[i], 30);
        char want[160];
        std::snprintf(want, sizeof want, "area \u00d7 %.3f  (det M^{n} = %.3f)", ratio, ratio);
        ASSERT_FALSE(f.figure.panels[i].notes.empty()) << i;
        EXPECT_EQ(f.figure.panels[i].notes[0].text, want) << runs[i].spec.scheme->info().name;
    }
}

TEST_F(LectureFigures, HullAndAreaOfKnownShapes) {
    const std::vector<glm::dvec2> square{{0, 0}, {2, 0}, {2, 2}, {0, 2}, {1, 1}, {0.5, 1.5}};
    const auto hull = analysis::convex_hull(square);
    EXPECT_EQ(hull.size(), 4u);
    EXPECT_DOUBLE_EQ(analysis::polygon_area(hull), 4.0);
}

TEST_F(LectureFigures, ThemesChangeTheBackgroundAndTransparentIsReallyTransparent) {
    const std::vector<std::string> small{"figure.width=700", "figure.height=300"};
    auto with = [&](const char* theme) {
        std::vector<std::string> sets = small;
        sets.push_back(std::string("figure.theme=") + theme);
        return render_scene("explicit-implicit.toml", sets);
    };
    const Rendered light = with("light"), dark = with("dark"), clear = with("transparent");
    EXPECT_EQ(light.image.get(2, 2), (io::Rgba8{255, 255, 255, 255}));
    const io::Rgba8 d = dark.image.get(2, 2);
    EXPECT_LT(d.r + d.g + d.b, 120);
    EXPECT_EQ(d.a, 255);
    EXPECT_EQ(clear.image.get(2, 2).a, 0);
    // the orbits keep their exact colour, opaque, on the transparent background
    const auto& g = clear.layout.panels[0];
    int exact_opaque = 0;
    for (int y = static_cast<int>(g.min.y); y < static_cast<int>(g.max.y); ++y)
        for (int x = static_cast<int>(g.min.x); x < static_cast<int>(g.max.x); ++x)
            exact_opaque +=
                near_color(clear.image.get(x, y), figure::scheme_color("forward-euler"), 6);
    EXPECT_GT(exact_opaque, 100);
}

TEST_F(LectureFigures, RenderingTwiceGivesIdenticalBytes) {
    const Rendered a =
        render_scene("explicit-implicit.toml", {"figure.width=640", "figure.height=360"});
    const Rendered b =
        render_scene("explicit-implicit.toml", {"figure.width=640", "figure.height=360"});
    EXPECT_EQ(a.image.width(), 640);
    EXPECT_TRUE(a.image == b.image);
}

}  // namespace
}  // namespace phasespace

namespace phasespace {
namespace {

TEST(SceneFigure, ADivergingRunIsClippedAndNotedAndLeavesTheOtherPanelsAlone) {
    const scene::Scene s = scene::parse_scene(R"(
[sim]
schemes = ["forward-euler", "symplectic-euler"]
dt = 0.5
steps = 2000
[[panel]]
kind = "phase"
repeat = "scheme"
overlays = ["divergence", "exact"]
)",
                                              "diverging.toml");
    const auto runs = figure::simulate_scene(s);
    ASSERT_EQ(runs.size(), 2u);
    EXPECT_EQ(runs[0].result.diverged(), 1u);  // forward Euler at omega dt = 5 overflows
    const figure::SceneFigure fig = figure::build_scene_figure(s, runs);
    ASSERT_EQ(fig.figure.panels.size(), 2u);
    const plot::Panel& fe = fig.figure.panels[0];
    // the window is set by the exact orbit (amplitude 1 m, 10 m/s), not by the blow-up
    ASSERT_TRUE(fe.x.limits && fe.y.limits);
    EXPECT_LT(fe.x.limits->second, 2);
    EXPECT_LT(fe.y.limits->second, 20);
    EXPECT_EQ(fe.x.limits, fig.figure.panels[1].x.limits);
    bool noted = false, leaves = false;
    for (const plot::Note& n : fe.notes) {
        noted |= n.text.find("diverged at t = ") != std::string::npos;
        leaves |= n.text.find("off the window") != std::string::npos;
    }
    EXPECT_TRUE(noted);
    EXPECT_TRUE(leaves);
    // the diverged step times dt is the time printed
    const std::int64_t step = *std::max_element(runs[0].result.nonfinite_step.begin(),
                                                runs[0].result.nonfinite_step.end());
    char want[64];
    std::snprintf(want, sizeof want, "t = %.4g s", static_cast<double>(step) * 0.5);
    bool exact_time = false;
    for (const plot::Note& n : fe.notes) exact_time |= n.text.find(want) != std::string::npos;
    EXPECT_TRUE(exact_time) << want;
}

TEST(SceneFigure, RepeatExpandsPanelsPerSchemeAndDt) {
    const scene::Scene s = scene::parse_scene(R"(
[sim]
schemes = ["heun", "rk4"]
dt = [0.01, 0.02, 0.04]
steps = 10
[[panel]]
kind = "phase"
repeat = "scheme-dt"
title = "{scheme} at {dt}"
[[panel]]
kind = "energy"
)",
                                              "grid.toml");
    const figure::SceneFigure fig = figure::build_scene_figure(s, figure::simulate_scene(s));
    ASSERT_EQ(fig.figure.panels.size(), 2u * 3u + 1u);
    EXPECT_EQ(fig.figure.panels[0].title, "Heun (RK2) at 0.01");
    EXPECT_EQ(fig.figure.panels[5].title, "RK4 at 0.04");
    EXPECT_EQ(fig.contents[6].kind, scene::PanelKind::energy);
    // every scheme x dt on one energy panel: at omega dt = 0.4 (15.7 samples per period) as
    // markers (draw = "auto"), the others as lines
    EXPECT_EQ(fig.figure.panels[6].series.size(), 4u);
    EXPECT_EQ(fig.figure.panels[6].markers.size(), 2u);
}

}  // namespace
}  // namespace phasespace

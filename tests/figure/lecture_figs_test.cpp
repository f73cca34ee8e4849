// The lecture figures of issue 14 part B: numbers in captions from the run, iterates as
// markers, the convergence fit over the asymptotic range, whole spirals, colour by parameter.
// Every expected value is computed here from the scene's numbers or from closed forms.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "../plot/wcag.h"
#include "core/error.h"
#include "figure/render.h"
#include "figure/runs.h"
#include "figure/scene_figure.h"
#include "figure/schemes.h"
#include "figure_fixture.h"
#include "plot/colormap.h"
#include "scene/caption.h"
#include "scene/scene.h"
#include "sim/registry.h"

namespace phasespace {
namespace {

using test::scene_file;

figure::SceneFigure build(const scene::Scene& s) {
    return figure::build_scene_figure(s, figure::simulate_scene(s));
}

/// "%.Nf" of x, as the test expects a caption to print it.
std::string fixed(double x, int digits) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, x);
    return buf;
}

/// Symplectic Euler's iterates (kick, then drift) from (1, 0), computed here.
std::vector<glm::dvec2> symplectic_iterates_for_test(double m, double k, double dt, int n) {
    std::vector<glm::dvec2> out{{1, 0}};
    double q = 1, v = 0;
    for (int i = 0; i < n; ++i) {
        v -= dt * k / m * q;
        q += dt * v;
        out.push_back({q, v});
    }
    return out;
}

// ---- numbers in titles ----------------------------------------------------------------------

TEST(Captions, SymplecticEllipseTitleCountsTheStepsOfItsRun) {
    const scene::Scene s = scene::load_scene(scene_file("symplectic-ellipse.toml"));
    ASSERT_TRUE(s.sim.duration);
    // the count from the scene's own numbers: duration / dt steps
    const long steps = std::lround(*s.sim.duration / s.sim.dt[0]);
    const figure::SceneFigure fig = build(s);
    ASSERT_EQ(fig.figure.panels.size(), 1u);
    EXPECT_EQ(fig.figure.panels[0].title, std::to_string(steps) + " steps of symplectic Euler");
    EXPECT_EQ(steps, 60);  // 4.2 s / 0.07 s
    // the run indeed took that many steps
    const auto runs = figure::simulate_scene(s);
    EXPECT_EQ(runs[0].trajectory.step(runs[0].trajectory.samples() - 1), steps);
    // omega dt = sqrt(k/m) dt, non-resonant 0.7
    const double omega_dt = std::sqrt(s.model.k[0] / s.model.m[0]) * s.sim.dt[0];
    EXPECT_NE(fig.figure.subtitle.find("\\omega\\Delta t = " + fixed(omega_dt, 1) + " "),
              std::string::npos)
        << fig.figure.subtitle;
}

TEST(Captions, FiveSchemesSubtitleStatesTheScenesNumbers) {
    const scene::Scene s = scene::load_scene(scene_file("five-schemes.toml"));
    const double dt = s.sim.dt[0], duration = *s.sim.duration;
    const double periods =
        duration * std::sqrt(s.model.k[0] / s.model.m[0]) / (2 * std::numbers::pi);
    const std::string want = "m = 1 kg, k = 100 N/m, q_0 = 1 m, \\dot{q}_0 = 0; \\Delta t = " +
                             std::string(dt == 0.01 ? "0.01" : "?") + " s (our default) for 3 s (" +
                             fixed(periods, 1) + " periods)";
    const figure::SceneFigure fig = build(s);
    EXPECT_EQ(fig.figure.subtitle.substr(0, want.size()), want);
    EXPECT_EQ(fixed(periods, 1), "4.8");
}

TEST(Captions, EveryLectureCaptionIsFilled) {
    const char* scenes[] = {"five-schemes.toml",
                            "explicit-implicit.toml",
                            "symplectic-ellipse.toml",
                            "phase-area.toml",
                            "energy.toml",
                            "convergence.toml",
                            "damped.toml",
                            "ensemble.toml"};
    for (const char* name : scenes) {
        const scene::Scene s = scene::load_scene(scene_file(name));
        const figure::SceneFigure fig = build(s);
        std::vector<std::string> texts{fig.figure.title, fig.figure.subtitle};
        for (const plot::Panel& p : fig.figure.panels) texts.push_back(p.title);
        for (const std::string& t : texts)
            for (const scene::CaptionField& f : scene::caption_fields()) {
                EXPECT_EQ(t.find(std::string("{") + f.name), std::string::npos)
                    << name << ": " << t;
            }
    }
}

// {q0}, {v0} of a ring or disk are its centre, as [initial] gives it, not the first state (a
// point on the ring or in the disk): the phase-area subtitle said "a disk around (1.009, 0)".
TEST(Captions, ARingOrDisksQ0AndV0AreItsCentre) {
    for (const char* kind : {"disk", "ring"}) {
        const scene::Scene s = scene::parse_scene(std::string(R"(
[initial]
kind = ")") + kind + R"("
n = 400
q0 = 1
v0 = -0.5
radius = 0.25
)",
                                                  "centre.toml");
        const std::vector<double> one{0.02};
        EXPECT_EQ(scene::fill_caption("around ({q0}, {v0})", s, one, "t"), "around (1, -0.5)")
            << kind;
        const std::vector<sim::PhasePoint> states = scene::initial_states(s);
        EXPECT_NE(states.front().q, 1.0) << kind;  // what the caption showed before
    }
    // a single state's and a line's: the first state
    const scene::Scene line = scene::parse_scene(R"(
[initial]
kind = "line"
n = 3
from = [0.5, 0.25]
to = [2, 0]
)",
                                                 "line.toml");
    EXPECT_EQ(scene::fill_caption("{q0} {v0}", line, {0.02}, "t"), "0.5 0.25");
}

TEST(Captions, PlaceholdersFormatsAndMarkup) {
    const scene::Scene s = scene::parse_scene(R"(
[model]
k = [50, 100, 200]
c = 1
[sim]
dt = [0.01, 0.02]
duration = 2.0
[animation]
fps = 24
)",
                                              "captions.toml");
    const std::vector<double> one{0.02};
    EXPECT_EQ(scene::fill_caption("{steps} steps of {dt} s", s, one, "t"), "100 steps of 0.02 s");
    EXPECT_EQ(scene::fill_caption("dt = {dt}", s, s.sim.dt, "t"), "dt = 0.01, 0.02");
    EXPECT_EQ(scene::fill_caption("{springs} springs, k {k_min} ... {k_max}", s, one, "t"),
              "3 springs, k 50 ... 200");
    // periods = 2 s * sqrt(50) / 2 pi for the first spring (k = 50)
    EXPECT_EQ(scene::fill_caption("{periods:.3f}", s, one, "t"),
              fixed(2 * std::sqrt(50.0) / (2 * std::numbers::pi), 3));
    EXPECT_EQ(scene::fill_caption("{energy_factor:.4f}", s, one, "t"),
              fixed(1 + 0.02 * 0.02 * 50, 4));
    EXPECT_EQ(scene::fill_caption("{zeta:.5f} at {fps} fps", s, one, "t"),
              fixed(1 / (2 * std::sqrt(50.0)), 5) + " at 24 fps");
    // forward Euler's radius factor |1 + lambda dt| with lambda = -c/2m + i sqrt(k/m - c^2/4m^2)
    const std::complex<double> lambda(-0.5, std::sqrt(50 - 0.25));
    EXPECT_EQ(scene::fill_caption("{fe_growth:.6f}", s, one, "t"),
              fixed(std::abs(1.0 + lambda * 0.02), 6));
    // markup braces are not placeholders; unknown names are kept
    EXPECT_EQ(scene::fill_caption("\\dot{q} q_{k} 10^{dt} {nope} {", s, one, "t"),
              "\\dot{q} q_{k} 10^{dt} {nope} {");
    EXPECT_THROW((void)scene::fill_caption("{dt:%d}", s, one, "t"), InvalidInput);
    EXPECT_EQ(scene::caption_number(0.7000000000000001), "0.7");
    EXPECT_EQ(scene::caption_number(3.0), "3");

    // a panel's limits: from its x_limits / y_limits, an error where it has none
    scene::Panel p;
    p.x_limits = std::array<double, 2>{0, 12.5};
    EXPECT_EQ(scene::fill_caption("t in [{x_min}, {x_max}] s", s, one, "t", &p),
              "t in [0, 12.5] s");
    EXPECT_THROW((void)scene::fill_caption("{y_max}", s, one, "t", &p), InvalidInput);
    EXPECT_THROW((void)scene::fill_caption("{x_max}", s, one, "t"), InvalidInput);
}

// The numbers that the energy and stability captions used to type by hand come from the scene:
// the log panel's "first 10 s" is its x_limits, the stability subtitle lists sim.dt.
TEST(Captions, TheLogPanelsSpanAndTheStabilityStepsComeFromTheScene) {
    const scene::Scene energy = scene::load_scene(scene_file("energy.toml"));
    ASSERT_TRUE(energy.panels.at(0).x_limits.has_value());
    const figure::SceneFigure e = build(energy);
    EXPECT_EQ(e.figure.panels.at(0).title,
              "E(t) / E(0), log scale, the first " +
                  scene::caption_number((*energy.panels[0].x_limits)[1]) + " s");
    EXPECT_EQ((*energy.panels[0].x_limits)[1], 10.0);

    const scene::Scene stability = scene::load_scene(scene_file("stability.toml"));
    std::string dts;
    for (const double dt : stability.sim.dt)
        dts += (dts.empty() ? "" : ", ") + scene::caption_number(dt);
    EXPECT_EQ(dts, "0.01, 0.1, 0.2");
    EXPECT_THAT(build(stability).figure.subtitle,
                ::testing::HasSubstr("\\Delta t = " + dts + " s"));
}

// ---- convergence ----------------------------------------------------------------------------

/// Forward Euler's global error sqrt(dq^2 + (dv/omega)^2) at T from (1, 0), by the closed form
/// of its step matrix: M = [[1, dt], [-w^2 dt, 1]] = r R(-phi) in (q, v/w) with r =
/// sqrt(1 + (w dt)^2), phi = atan(w dt); after n steps the state is r^n (cos n phi, -sin n phi).
double forward_euler_error(double w, double T, long n) {
    const double dt = T / static_cast<double>(n);
    const double r = std::pow(1 + w * w * dt * dt, 0.5 * static_cast<double>(n));
    const double phi = static_cast<double>(n) * std::atan(w * dt);
    return std::hypot(r * std::cos(phi) - std::cos(w * T), -r * std::sin(phi) + std::sin(w * T));
}

double slope_of(const std::string& label) {
    const std::size_t at = label.rfind("slope ");
    return at == std::string::npos ? std::nan("") : std::stod(label.substr(at + 6));
}

TEST(Convergence, FittedSlopesReadTheTheoreticalOrder) {
    const scene::Scene s = scene::load_scene(scene_file("convergence.toml"));
    const figure::SceneFigure fig = build(s);
    ASSERT_EQ(fig.figure.panels.size(), 3u);
    int lines = 0;
    for (std::size_t k = 0; k < fig.figure.panels.size(); ++k) {
        for (const plot::Series& ser : fig.figure.panels[k].series) {
            if (ser.label.empty()) continue;
            ++lines;
            // every scheme named in the label has the order the label reads, to 2 decimals
            const std::string names = ser.label.substr(0, ser.label.rfind(':'));
            const double slope = slope_of(ser.label);
            int named = 0;
            for (const std::string& sc : s.sim.schemes) {
                const std::string t = figure::scheme_title(sc);
                const std::size_t at = names.find(t);
                if (at == std::string::npos) continue;
                const bool whole =
                    (at == 0 || names.compare(at - 3, 3, " = ") == 0) &&
                    (at + t.size() == names.size() || names.compare(at + t.size(), 3, " = ") == 0);
                if (!whole) continue;
                ++named;
                EXPECT_EQ(fixed(slope, 2), fixed(sim::find_scheme(sc)->info().order, 2))
                    << ser.label;
            }
            EXPECT_GE(named, 1) << ser.label;
        }
    }
    EXPECT_GE(lines, 9);  // 13 schemes, some merged
    // coincident lines merged: Heun, midpoint and Ralston agree for the linear spring
    bool merged = false;
    for (const plot::Series& ser : fig.figure.panels[1].series)
        merged |= ser.label.find(figure::scheme_title("midpoint") + " = " +
                                 figure::scheme_title("ralston")) != std::string::npos;
    EXPECT_TRUE(merged);
}

TEST(Convergence, ForwardEulerFitAgreesWithAnIndependentFit) {
    const scene::Scene s = scene::load_scene(scene_file("convergence.toml"));
    const scene::Panel& spec = s.panels[0];
    const double w = std::sqrt(s.model.k[0] / s.model.m[0]), T = spec.convergence_duration;
    // the sweep's time steps, each ending a whole number of steps at T, and an independent fit
    // over those with w^2 T dt / 2 <= 0.005 (where the error's relative curvature is that small)
    double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
    for (int i = 0; i < spec.convergence_points; ++i) {
        const double dt_try = spec.convergence_dt[1] *
                              std::pow(spec.convergence_dt[0] / spec.convergence_dt[1],
                                       static_cast<double>(i) / (spec.convergence_points - 1));
        const long steps = std::max(1L, std::lround(T / dt_try));
        const double dt = T / static_cast<double>(steps);
        if (w * w * T * dt / 2 > 0.005) continue;
        const double x = std::log(dt), y = std::log(forward_euler_error(w, T, steps));
        sx += x, sy += y, sxx += x * x, sxy += x * y, n += 1;
    }
    ASSERT_GE(n, 4);
    const double independent = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    EXPECT_NEAR(independent, 1.0, 0.005);
    const figure::SceneFigure fig = build(s);
    double shown = std::nan("");
    for (const plot::Series& ser : fig.figure.panels[0].series)
        if (ser.label.rfind(figure::scheme_title("forward-euler") + ":", 0) == 0)
            shown = slope_of(ser.label);
    EXPECT_NEAR(shown, independent, 0.006);
    // the old fit over the whole range [5e-4, 0.02] read 1.12: that is not what is shown
    EXPECT_LT(std::abs(shown - 1), 0.005);
}

TEST(Convergence, AxesHugTheDataAndTheLabelDefinesTheError) {
    const scene::Scene s = scene::load_scene(scene_file("convergence.toml"));
    const figure::SceneFigure fig = build(s);
    const plot::Panel& p = fig.figure.panels[0];
    // the study's numbers in the title, from the panel's keys
    const scene::Panel& spec = s.panels[0];
    const double omega_dt_max = std::sqrt(s.model.k[0] / s.model.m[0]) * spec.convergence_dt[1];
    EXPECT_EQ(p.title, "the lecture's five: T = " + fixed(spec.convergence_duration, 0) +
                           " s, \\omega\\Delta t \\leq " + fixed(omega_dt_max, 1));
    EXPECT_NE(p.y.label.find("\\Delta q"), std::string::npos);
    EXPECT_NE(p.y.label.find("[m]"), std::string::npos);
    double lo = 1e300, hi = 0;
    for (const plot::Series& ser : p.series)
        for (const auto& pt : ser.points) lo = std::min(lo, pt.y), hi = std::max(hi, pt.y);
    ASSERT_TRUE(p.y.limits);
    // no more than a factor 3 of empty axis on either side (not padded to whole decades)
    EXPECT_LE(p.y.limits->second / p.y.limits->first, hi / lo * 9 * 1.0001);
    EXPECT_LE(p.y.limits->second / hi, 3.0);
    EXPECT_LE(lo / p.y.limits->first, 3.0);
    // reference triangles: closed polylines without a label
    int triangles = 0;
    for (const plot::Series& ser : p.series)
        triangles += ser.label.empty() && ser.points.size() == 4 && ser.points[0] == ser.points[3];
    EXPECT_GE(triangles, 3);  // orders 1, 2 and 4 on the lecture's five
}

// ---- damped ---------------------------------------------------------------------------------

TEST(Damped, TheTimeStepIsAwayFromForwardEulersNeutralCoincidence) {
    const scene::Scene s = scene::load_scene(scene_file("damped.toml"));
    const double m = s.model.m[0], k = s.model.k[0], c = s.model.c[0], dt = s.sim.dt[0];
    const std::complex<double> lambda(-c / (2 * m), std::sqrt(k / m - c * c / (4 * m * m)));
    const double growth = std::abs(1.0 + lambda * dt);
    EXPECT_GT(std::abs(growth - 1), 0.005);  // dt = 0.02 gave exactly 1
    const figure::SceneFigure fig = build(s);
    EXPECT_NE(fig.figure.subtitle.find(fixed(growth, 4)), std::string::npos) << fig.figure.subtitle;
}

// ---- time panels: every spring --------------------------------------------------------------

TEST(TimePanels, EnergyAndPositionPlotEverySpringAndSaySo) {
    const scene::Scene s = scene::parse_scene(R"(
[model]
k = [50, 100, 200]
[sim]
schemes = ["rk4"]
dt = 0.01
steps = 100
[[panel]]
kind = "energy"
[[panel]]
kind = "position"
)",
                                              "springs.toml");
    const figure::SceneFigure fig = build(s);
    for (const plot::Panel& p : fig.figure.panels) {
        ASSERT_EQ(p.series.size(), 3u);
        EXPECT_EQ(p.series[0].label, figure::scheme_title("rk4") + " (all 3 springs)");
        // spring 2 (k = 200) is the fastest: q(t) = cos(sqrt(200) t) near t = 1
        const auto& last = p.series[2].points.back();
        EXPECT_NEAR(last.x, 1.0, 1e-12);
        if (&p == &fig.figure.panels[1]) {
            EXPECT_NEAR(last.y, std::cos(std::sqrt(200.0)), 1e-4);
        }
    }
}

// ---- the new figures -------------------------------------------------------------------------

TEST(NewFigures, PhasePlaneSketchSaysInwardLosesAndOutwardGainsEnergy) {
    const scene::Scene s = scene::load_scene(scene_file("phase-plane.toml"));
    const figure::SceneFigure fig = build(s);
    ASSERT_EQ(fig.figure.panels.size(), 1u);
    const plot::Panel& p = fig.figure.panels[0];
    const double m = s.model.m[0], k = s.model.k[0];
    const auto energy = [&](glm::dvec2 x) { return (m * x.y * x.y + k * x.x * x.x) / 2; };
    int out = 0, in = 0;
    for (const plot::Arrow& a : p.arrows) {
        if (a.width < 2.5f) continue;  // the flow field's light arrows
        const bool gains = energy(a.to) > energy(a.from) * 1.01;
        const bool loses = energy(a.to) < energy(a.from) * 0.99;
        for (const plot::Note& n : p.notes) {
            if (n.color != a.color) continue;
            if (n.text == "outward = gaining energy") out += gains;
            if (n.text == "inward = losing energy") in += loses;
        }
    }
    EXPECT_EQ(out, 1);
    EXPECT_EQ(in, 1);
    int axes_notes = 0;
    for (const plot::Note& n : p.notes)
        axes_notes += n.text.rfind("q = 0:", 0) == 0 || n.text.rfind("v = 0:", 0) == 0;
    EXPECT_EQ(axes_notes, 2);
}

TEST(NewFigures, SymplecticEulerIsBoundedBelowTwoAndBlowsUpAbove) {
    const scene::Scene s = scene::load_scene(scene_file("symplectic-limit.toml"));
    const figure::SceneFigure fig = build(s);
    ASSERT_EQ(fig.figure.panels.size(), 2u);
    const double m = s.model.m[0], k = s.model.k[0], w = std::sqrt(k / m);
    for (std::size_t i = 0; i < 2; ++i) {
        const double dt = s.sim.dt[i];
        const std::string want = "\\omega\\Delta t = " + fixed(w * dt, 1) + ": " +
                                 std::to_string(s.sim.steps) + " steps";
        EXPECT_EQ(fig.figure.panels[i].title, want);
        // the iterates, computed here
        const auto it = symplectic_iterates_for_test(m, k, dt, static_cast<int>(s.sim.steps));
        double qmax = 0;
        for (const auto& x : it) qmax = std::max(qmax, std::abs(x.x));
        bool ellipse = false;
        for (const plot::Series& ser : fig.figure.panels[i].series)
            ellipse |= ser.label == "conserved ellipse";
        if (w * dt < 2) {
            EXPECT_LT(qmax, 5.0);  // bounded: on the modified ellipse
            EXPECT_TRUE(ellipse);
        } else {
            EXPECT_GT(qmax, 500.0);  // an eigenvalue below -1: |q| grows ~ 1.88^n
            EXPECT_FALSE(ellipse);   // the modified energy is indefinite: no ellipse
        }
        // the whole orbit is in the window
        const plot::Panel& p = fig.figure.panels[i];
        ASSERT_TRUE(p.x.limits);
        EXPECT_GE(p.x.limits->second, qmax);
        // drawn as dots on a thin line (draw = "both")
        EXPECT_FALSE(p.markers.empty());
    }
}

TEST(NewFigures, PositionsShowEveryLectureSchemeAndForwardEulersGrowth) {
    const scene::Scene s = scene::load_scene(scene_file("positions.toml"));
    const figure::SceneFigure fig = build(s);
    ASSERT_EQ(fig.figure.panels.size(), 1u);
    const plot::Panel& p = fig.figure.panels[0];
    int named = 0;
    for (const std::string& sc : s.sim.schemes)
        for (const plot::Series& ser : p.series) named += ser.label == figure::scheme_title(sc);
    EXPECT_EQ(named, 5);
    // forward Euler's last q against the closed form r^n cos(n phi)
    const double w = std::sqrt(s.model.k[0] / s.model.m[0]), dt = s.sim.dt[0];
    const long n = std::lround(*s.sim.duration / dt);
    const double want = std::pow(1 + w * w * dt * dt, 0.5 * static_cast<double>(n)) *
                        std::cos(static_cast<double>(n) * std::atan(w * dt));
    for (const plot::Series& ser : p.series)
        if (ser.label == figure::scheme_title("forward-euler")) {
            EXPECT_NEAR(ser.points.back().x, *s.sim.duration, 1e-12);
            EXPECT_NEAR(ser.points.back().y, want, 1e-9 * std::abs(want) + 1e-12);
        }
}

// ---- colour map -----------------------------------------------------------------------------

TEST(ColorMap, LightnessRisesMonotonicallyAndColoursAreInGamut) {
    double previous = -1;
    for (int i = 0; i <= 256; ++i) {
        const double t = i / 256.0;
        const plot::Color c = plot::perceptual_color(t);
        for (float ch : {c.r, c.g, c.b}) {
            EXPECT_GE(ch, 0.0f);
            EXPECT_LE(ch, 1.0f);
        }
        // the forward Oklab transform of the map's colour gives back the path's lightness
        const double L = plot::oklab_lightness(c);
        EXPECT_NEAR(L, 0.32 + 0.60 * t, 2e-3) << t;
        EXPECT_GT(L, previous);
        previous = L;
    }
    // dark violet to yellow: blue dominates at 0, red and green at 1
    const plot::Color a = plot::perceptual_color(0), b = plot::perceptual_color(1);
    EXPECT_GT(a.b, a.g);
    EXPECT_GT(b.r + b.g, 2 * b.b + 0.5f);
}

TEST(ColorMap, EachThemeRunsOverTheLightnessThatReadsOnItsGround) {
    // light grounds keep the map's dark end and lose its light one; dark grounds the reverse;
    // within a theme's range the lightness still rises linearly along the whole hue path
    const plot::Theme light = plot::make_theme("light"), dark = plot::make_theme("dark");
    const plot::Theme tl = plot::make_theme("transparent-light");
    const plot::Theme td = plot::make_theme("transparent-dark");
    for (const plot::Theme* t : {&light, &tl}) {
        EXPECT_DOUBLE_EQ(t->map_lightness_lo, 0.32);
        EXPECT_GT(t->map_lightness_hi, 0.55);  // a usable range remains
        EXPECT_LT(t->map_lightness_hi, 0.75);  // yellow on white (L 0.92) is gone
    }
    for (const plot::Theme* t : {&dark, &td}) {
        EXPECT_DOUBLE_EQ(t->map_lightness_hi, 0.92);
        EXPECT_GT(t->map_lightness_lo, 0.40);
        EXPECT_LT(t->map_lightness_lo, 0.70);
    }
    for (const plot::Theme* t : {&light, &dark, &tl, &td})
        for (int i = 0; i <= 16; ++i) {
            const double u = i / 16.0;
            EXPECT_NEAR(plot::oklab_lightness(plot::map_color(*t, u)),
                        t->map_lightness_lo + (t->map_lightness_hi - t->map_lightness_lo) * u,
                        2e-3);
        }
}

// ---- rendered pixel facts ----------------------------------------------------------------------

using test::Rendered;

class PartBFigures : public test::FigureSuite {
  protected:
    static Rendered render(const char* name, const std::vector<std::string>& sets = {}) {
        return render_scene(name, sets);
    }
};

bool near_color(io::Rgba8 p, plot::Color c, int tolerance = 40) {
    auto ch = [](float v) { return static_cast<int>(std::lround(v * 255)); };
    return std::abs(p.r - ch(c.r)) + std::abs(p.g - ch(c.g)) + std::abs(p.b - ch(c.b)) <= tolerance;
}

/// Whether any pixel within `radius` of `at` is near `color`.
bool ink_near(const io::Image& img, glm::vec2 at, float radius, plot::Color color) {
    for (int y = static_cast<int>(at.y - radius); y <= static_cast<int>(at.y + radius); ++y)
        for (int x = static_cast<int>(at.x - radius); x <= static_cast<int>(at.x + radius); ++x)
            if (x >= 0 && y >= 0 && x < img.width() && y < img.height() &&
                std::hypot(x + 0.5f - at.x, y + 0.5f - at.y) <= radius &&
                near_color(img.get(x, y), color))
                return true;
    return false;
}

/// Symplectic Euler's iterates of the lecture spring from (1, 0), computed here.
std::vector<glm::dvec2> symplectic_iterates(double m, double k, double dt, int n) {
    std::vector<glm::dvec2> out{{1, 0}};
    double q = 1, v = 0;
    for (int i = 0; i < n; ++i) {
        v -= dt * k / m * q;
        q += dt * v;
        out.push_back({q, v});
    }
    return out;
}

TEST_F(PartBFigures, IteratesAreMarkersNotChordsUnlessLinesAreAskedFor) {
    const scene::Scene s = scene::load_scene(scene_file("symplectic-ellipse.toml"));
    const int steps = static_cast<int>(std::lround(*s.sim.duration / s.sim.dt[0]));
    const auto it = symplectic_iterates(s.model.m[0], s.model.k[0], s.sim.dt[0], steps);
    const plot::Color col = figure::scheme_color("symplectic-euler");
    // "auto" at 9 samples per period is markers; "markers" the same; "lines" joins them
    const std::vector<std::string> bare{"panel.0.overlays=[]", "panel.0.legend=false",
                                        "figure.width=900", "figure.height=820"};
    auto with = [&](const char* draw) {
        std::vector<std::string> sets = bare;
        if (draw) sets.push_back(std::string("panel.0.draw=\"") + draw + "\"");
        return render("symplectic-ellipse.toml", sets);
    };
    for (const char* draw : {static_cast<const char*>(nullptr), "markers", "lines"}) {
        const Rendered r = with(draw);
        const auto& g = r.layout.panels[0];
        int iterates_inked = 0, chords_inked = 0;
        for (int i = 0; i + 1 < static_cast<int>(it.size()); ++i) {
            iterates_inked += ink_near(r.image, g.to_pixel(it[i]), 2, col);
            // the chord's midpoint lies inside the ellipse, well away from every iterate
            chords_inked += ink_near(r.image, g.to_pixel(0.5 * (it[i] + it[i + 1])), 1.5f, col);
        }
        const int n = static_cast<int>(it.size()) - 1;
        EXPECT_EQ(iterates_inked, n) << (draw ? draw : "auto");
        if (draw && std::string(draw) == "lines") {
            EXPECT_EQ(chords_inked, n);
        } else {
            EXPECT_EQ(chords_inked, 0) << (draw ? draw : "auto");
        }
    }
}

TEST_F(PartBFigures, TheExplodingPanelShowsTheWholeSpiralAndItsEnd) {
    const scene::Scene s = scene::load_scene(scene_file("explicit-implicit.toml"));
    const Rendered r = render("explicit-implicit.toml", {"figure.width=1200", "figure.height=640"});
    const auto& g = r.layout.panels[0];
    // forward Euler from (1, 0): the closed form r^n (cos n phi, -w sin n phi)
    const double w = std::sqrt(s.model.k[0] / s.model.m[0]), dt = s.sim.dt[0];
    const long n = std::lround(*s.sim.duration / dt);
    double qmax = 0, vmax = 0;
    glm::dvec2 end{};
    for (long i = 0; i <= n; ++i) {
        const double rad = std::pow(1 + w * w * dt * dt, 0.5 * static_cast<double>(i));
        const double phi = static_cast<double>(i) * std::atan(w * dt);
        const glm::dvec2 st{rad * std::cos(phi), -w * rad * std::sin(phi)};
        qmax = std::max(qmax, std::abs(st.x)), vmax = std::max(vmax, std::abs(st.y));
        end = st;
    }
    EXPECT_GT(qmax, 2.0);  // it does explode: beyond the exact window (1.45)
    // the whole spiral inside the window
    EXPECT_GE(g.x.second, qmax);
    EXPECT_LE(g.x.first, -qmax);
    EXPECT_GE(g.y.second, vmax);
    EXPECT_LE(g.y.first, -vmax);
    // the end marker inside the plot rectangle, drawn in the scheme's colour
    const glm::vec2 at = g.to_pixel(end);
    EXPECT_GT(at.x, g.min.x + 6);
    EXPECT_LT(at.x, g.max.x - 6);
    EXPECT_GT(at.y, g.min.y + 6);
    EXPECT_LT(at.y, g.max.y - 6);
    EXPECT_TRUE(near_color(r.image.get(static_cast<int>(at.x), static_cast<int>(at.y)),
                           figure::scheme_color("forward-euler")));
}

TEST_F(PartBFigures, EnsembleColoursSpringsByStiffnessWithAColourBar) {
    const scene::Scene s = scene::load_scene(scene_file("ensemble.toml"));
    const Rendered r = render("ensemble.toml", {"figure.width=1200", "figure.height=600"});
    const plot::Theme light = plot::make_theme("light");  // the scene's
    for (const auto& g : r.layout.panels) {
        ASSERT_GT(g.bar_max.y - g.bar_min.y, 100);
        ASSERT_GT(g.bar_max.x - g.bar_min.x, 10);
        EXPECT_GT(g.bar_min.x, g.max.x);  // right of the plot
        EXPECT_LE(g.bar_max.x, static_cast<float>(r.image.width()));
        // the bar's centre column, bottom to top: lightness rises; the ends are the map's ends
        const int x = static_cast<int>(0.5f * (g.bar_min.x + g.bar_max.x));
        double previous = -1;
        int rises = 0;
        const int y0 = static_cast<int>(g.bar_max.y) - 3, y1 = static_cast<int>(g.bar_min.y) + 3;
        for (int y = y0; y >= y1; y -= 4) {
            const io::Rgba8 p = r.image.get(x, y);
            const double L = plot::oklab_lightness({p.r / 255.0f, p.g / 255.0f, p.b / 255.0f, 1});
            EXPECT_GE(L, previous - 0.01) << y;
            rises += L > previous;
            previous = L;
        }
        EXPECT_GT(rises, (y0 - y1) / 8);
        EXPECT_TRUE(near_color(r.image.get(x, y0), plot::map_color(light, 0), 24));
        EXPECT_TRUE(near_color(r.image.get(x, y1), plot::map_color(light, 1), 24));
    }
    // the orbits wear the map's colours: the stiffest spring's yellow and the softest's violet
    const auto& g = r.layout.panels[1];  // symplectic Euler: closed orbits
    int soft = 0, stiff = 0;
    for (int y = static_cast<int>(g.min.y) + 2; y < static_cast<int>(g.max.y) - 2; ++y)
        for (int x = static_cast<int>(g.min.x) + 2; x < static_cast<int>(g.max.x) - 2; ++x) {
            soft += near_color(r.image.get(x, y), plot::map_color(light, 0), 30);
            stiff += near_color(r.image.get(x, y), plot::map_color(light, 1), 30);
        }
    EXPECT_GT(soft, 20);
    EXPECT_GT(stiff, 20);
    (void)s;
}

TEST_F(PartBFigures, ModifiedEnergyIsDashedOverRk4sLineAtOne) {
    // the linear panel: RK4's energy and symplectic Euler's modified energy both lie on E = 1
    // (RK4 loses (omega dt)^6 / 72 per step: 1e-4 over the run, a tenth of a pixel); the
    // modified energy, dashed in the text colour, is drawn over RK4, which shows in its gaps
    const Rendered r = render("energy.toml", {"figure.width=1000", "figure.height=800"});
    ASSERT_EQ(r.layout.panels.size(), 2u);
    const auto& g = r.layout.panels[1];
    const plot::Theme theme = plot::make_theme("light");
    const plot::Color rk4 = figure::scheme_color("rk4");
    const int y1 = static_cast<int>(g.to_pixel({0, 1.0}).y);
    int columns = 0, dash_columns = 0, rk4_columns = 0;
    // the columns where the legend's box (whichever corner it is in) covers the line at E = 1
    const auto under_legend = [&](int x) {
        for (const plot::LaidText& t : r.layout.texts)
            if (t.kind == plot::LaidText::Kind::legend && t.panel == 1 && t.text.empty() &&
                x >= t.box.min.x - 1 && x <= t.box.max.x + 1 && y1 + 3 >= t.box.min.y &&
                y1 - 3 <= t.box.max.y)
                return true;
        return false;
    };
    // the run but its start (where Heun and symplectic Euler are still near 1), off the legend
    for (int x = static_cast<int>(g.min.x) + 30; x < static_cast<int>(g.max.x) - 4; ++x) {
        if (under_legend(x)) continue;
        ++columns;
        bool dash = false, line = false;
        for (int y = y1 - 2; y <= y1 + 2; ++y) {
            dash |= near_color(r.image.get(x, y), theme.text, 60);
            line |= near_color(r.image.get(x, y), rk4, 40);
        }
        dash_columns += dash, rk4_columns += line;
    }
    ASSERT_GT(columns, 200);
    // a dash of 6 px and a gap of 5: about half the columns show each
    EXPECT_GT(dash_columns, columns / 4) << dash_columns << " of " << columns;
    EXPECT_GT(rk4_columns, columns / 4) << rk4_columns << " of " << columns;
    EXPECT_LT(dash_columns, columns) << "no gaps: RK4 is hidden";
}

/// Pixel (x, y) of a transparent render composited over the opaque `slide`.
plot::Color over_slide(const io::Image& img, int x, int y, plot::Color slide) {
    const io::Rgba8 p = img.get(x, y);
    const float a = p.a / 255.0f;
    return {p.r / 255.0f * a + slide.r * (1 - a), p.g / 255.0f * a + slide.g * (1 - a),
            p.b / 255.0f * a + slide.b * (1 - a), 1};
}

TEST_F(PartBFigures, NotesOnTheTransparentThemesReadOnTheirSlides) {
    // On a transparent theme a note's box is the colour of the slide the theme is made for,
    // opaque. Composited over that slide (white for transparent-light; black and #303030
    // for transparent-dark), the text's ink against the box's median colour has a WCAG
    // contrast of at least 4.5. Figures with notes over data: shaded regions (stability),
    // the area notes (phase-area), the off-window note over the ensemble's dense orbits
    // (without the box, measured 2026-12-22: 2.4 on transparent-dark over black).
    struct Slide {
        const char* theme;
        plot::Color colour;
    };
    const Slide slides[] = {{"transparent-light", {1, 1, 1, 1}},
                            {"transparent-dark", {0, 0, 0, 1}},
                            {"transparent-dark", {48 / 255.0f, 48 / 255.0f, 48 / 255.0f, 1}}};
    int checked = 0;
    double worst = 1e9;
    std::string worst_note;
    for (const char* name : {"stability.toml", "phase-area.toml", "ensemble.toml"}) {
        for (const char* theme : {"transparent-light", "transparent-dark"}) {
            const Rendered r = render(name, {std::string("figure.theme=\"") + theme + "\"",
                                             "figure.width=1200", "figure.height=720"});
            for (const Slide& slide : slides) {
                if (std::string(slide.theme) != theme) continue;
                for (std::size_t n = 0; n < r.layout.texts.size(); ++n) {
                    const plot::LaidText& box = r.layout.texts[n];
                    if (box.kind != plot::LaidText::Kind::note || !box.text.empty()) continue;
                    const plot::LaidText& text = r.layout.texts.at(n + 1);  // its text
                    ASSERT_EQ(text.group, box.group);
                    const int x0 = static_cast<int>(std::ceil(box.box.min.x)) + 1;
                    const int y0 = static_cast<int>(std::ceil(box.box.min.y)) + 1;
                    const int x1 = static_cast<int>(box.box.max.x) - 1;
                    const int y1 = static_cast<int>(box.box.max.y) - 1;
                    std::vector<double> lum;
                    std::vector<plot::Color> px;
                    for (int y = y0; y <= y1; ++y)
                        for (int x = x0; x <= x1; ++x) {
                            px.push_back(over_slide(r.image, x, y, slide.colour));
                            lum.push_back(test::luminance(px.back()));
                        }
                    ASSERT_FALSE(px.empty());
                    std::vector<double> sorted = lum;
                    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2,
                                     sorted.end());
                    const double ground = sorted[sorted.size() / 2];
                    // the ink: the pixel farthest in luminance from the ground
                    double best = 1;
                    for (const plot::Color& c : px) {
                        const double l = test::luminance(c);
                        best = std::max(
                            best, (std::max(l, ground) + 0.05) / (std::min(l, ground) + 0.05));
                    }
                    ++checked;
                    const std::string what =
                        std::string(name) + " on " + theme + ": note '" + text.text + "'";
                    if (best < worst) worst = best, worst_note = what;
                    EXPECT_GE(best, 4.5) << what;
                }
            }
        }
    }
    EXPECT_GE(checked, 20);
    std::printf("[ measured ] %d notes on their slides; the least contrast %.2f (%s)\n", checked,
                worst, worst_note.c_str());
}

}  // namespace
}  // namespace phasespace

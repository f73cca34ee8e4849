// The nonlinear lecture figures and their phase-portrait overlays, built from the scenes in
// assets/scenes/: what each figure claims is checked on its runs and its plot items.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "figure/pieces.h"
#include "figure/samples.h"
#include "figure_fixture.h"

namespace phasespace {
namespace {

using test::scene_file;
constexpr double kPi = std::numbers::pi;

struct Built {
    scene::Scene scene;
    std::vector<sim::BatchRun> runs;
    figure::SceneFigure fig;
};

Built build(const char* name) {
    Built b{scene::load_scene(scene_file(name)), {}, {}};
    b.runs = figure::simulate_scene(b.scene);
    b.fig = figure::build_scene_figure(b.scene, b.runs);
    return b;
}

const sim::BatchRun& run_of(const Built& b, const std::string& scheme) {
    for (const sim::BatchRun& r : b.runs)
        if (r.spec.scheme->info().name == scheme) return r;
    throw std::runtime_error("no run of " + scheme);
}

const plot::Markers* markers_labelled(const plot::Panel& p, const std::string& label) {
    for (const plot::Markers& m : p.markers)
        if (m.label == label) return &m;
    return nullptr;
}

const plot::Series* series_labelled(const plot::Panel& p, const std::string& label) {
    for (const plot::Series& s : p.series)
        if (s.label == label) return &s;
    return nullptr;
}

TEST(PortraitFigures, PendulumForwardEulerCrossesTheSeparatrixSymplecticEulerDoesNot) {
    const Built b = build("pendulum.toml");
    const double g = 9.81, separatrix = 2 * g;  // m = L = 1: E = v^2 / 2 + g (1 - cos q)
    auto energy = [&](const sim::BatchRun& r, std::size_t i) {
        const double q = r.final_state.q[i], v = r.final_state.v[i];
        return 0.5 * v * v + g * (1 - std::cos(q));
    };
    // the start q0 = 2.6 lies inside the eye: E = g (1 - cos 2.6) = 18.6 < 2 g
    EXPECT_LT(g * (1 - std::cos(2.6)), separatrix);
    EXPECT_GT(energy(run_of(b, "forward-euler"), 2), separatrix);
    EXPECT_LT(energy(run_of(b, "symplectic-euler"), 2), separatrix);
    ASSERT_EQ(b.fig.figure.panels.size(), 5u);
    for (const plot::Panel& p : b.fig.figure.panels) {
        // equilibria: the centre at 0, the saddles at -pi and pi, both shown at pi when wrapped
        const plot::Markers* centre = markers_labelled(p, "centre");
        const plot::Markers* saddle = markers_labelled(p, "saddle");
        ASSERT_NE(centre, nullptr);
        ASSERT_NE(saddle, nullptr);
        ASSERT_EQ(centre->points.size(), 1u);
        EXPECT_NEAR(centre->points[0].x, 0, 1e-12);
        for (const glm::dvec2 s : saddle->points) EXPECT_NEAR(s.x, kPi, 1e-9);
        ASSERT_NE(series_labelled(p, "separatrix"), nullptr);
        ASSERT_NE(series_labelled(p, "energy levels"), nullptr);
        // wrapped: every q in (-pi, pi], and no segment jumps across the panel
        for (const plot::Series& s : p.series)
            for (std::size_t j = 0; j < s.points.size(); ++j) {
                const glm::dvec2 a = s.points[j];
                if (!std::isfinite(a.x)) continue;
                EXPECT_GT(a.x, -kPi - 1e-12);
                EXPECT_LE(a.x, kPi + 1e-12);
                if (j + 1 < s.points.size() && std::isfinite(s.points[j + 1].x)) {
                    EXPECT_LE(std::fabs(s.points[j + 1].x - a.x), kPi);
                }
            }
    }
}

TEST(PortraitFigures, VanDerPolRk4FollowsTheReferenceForwardEulerDoesNot) {
    const Built b = build("van-der-pol.toml");
    ASSERT_EQ(b.fig.figure.panels.size(), 2u);
    const plot::Series* ref = series_labelled(b.fig.figure.panels[0], "reference");
    ASSERT_NE(ref, nullptr);
    EXPECT_NE(markers_labelled(b.fig.figure.panels[0], "unstable focus"), nullptr);
    EXPECT_NE(series_labelled(b.fig.figure.panels[0], "nullcline \\dot{v} = 0"), nullptr);
    // the reference of spring 0 (from inside) ends where RK4's run ends
    const glm::dvec2 end = ref->points.back();
    const sim::BatchRun& rk4 = run_of(b, "rk4");
    const sim::BatchRun& fe = run_of(b, "forward-euler");
    const double rk4_err = std::hypot(rk4.final_state.q[0] - end.x, rk4.final_state.v[0] - end.y);
    const double fe_err = std::hypot(fe.final_state.q[0] - end.x, fe.final_state.v[0] - end.y);
    EXPECT_LT(rk4_err, 0.05);
    EXPECT_GT(fe_err, 0.5);
}

TEST(PortraitFigures, DrivenDampedPoincareSectionEndsAtTheSteadyState) {
    const Built b = build("driven-damped.toml");
    const plot::Markers* section =
        markers_labelled(b.fig.figure.panels[0], "Poincar\u00e9 section, t = 2\\pi n / \\Omega");
    ASSERT_NE(section, nullptr);
    const double m = 1, k = 1, c = 0.2, F0 = 0.5, Om = 1.4;
    // floor(60 Omega / 2 pi) + 1 periods, from the start
    EXPECT_EQ(section->points.size(), 14u);
    EXPECT_EQ(section->points[0], glm::dvec2(2, 0));
    const std::complex<double> X = F0 / std::complex<double>(k - m * Om * Om, c * Om);
    const glm::dvec2 last = section->points.back();
    // the transient decays as exp(-c t / 2 m): at t = 13 x 2 pi / Omega, exp(-5.8) of its start
    EXPECT_LT(std::hypot(last.x - X.real(), last.y + Om * X.imag()), 2 * std::exp(-5.8) * 1.5);
    EXPECT_GT(std::hypot(section->points[1].x - X.real(), section->points[1].y + Om * X.imag()),
              0.5);
}

TEST(PortraitFigures, StiffSpringForwardEulerGainsBackwardEulerLosesEnergy) {
    const Built b = build("stiff-spring.toml");
    auto energy = [](const sim::BatchRun& r) {
        const double q = r.final_state.q[0], v = r.final_state.v[0];
        return 0.5 * v * v + 200 * q * q + 100 * q * q * q * q;
    };
    const double start = 200 * 0.25 + 100 * 0.0625;
    // forward Euler overflows (the note "diverged at t = ...")
    EXPECT_GT(run_of(b, "forward-euler").result.diverged(), 0u);
    EXPECT_EQ(run_of(b, "backward-euler").result.diverged(), 0u);
    EXPECT_LT(energy(run_of(b, "backward-euler")), 0.5 * start);
}

TEST(PortraitFigures, FlowFieldOfAGeneralForceFollowsItsRate) {
    const scene::Scene s = scene::parse_scene(R"(
[figure]
width = 320
height = 240
[model]
force = "pendulum"
k = 1
[initial]
q0 = 1
[sim]
schemes = ["rk4"]
dt = 0.05
steps = 20
[[panel]]
overlays = ["flow-field", "streamlines"]
x_limits = [-3, 3]
y_limits = [-6, 6]
equal_aspect = false
)",
                                              "flow.toml");
    const figure::SceneFigure fig = figure::build_scene_figure(s, figure::simulate_scene(s));
    const plot::Panel& p = fig.figure.panels.at(0);
    const plot::Series* lines = series_labelled(p, "streamlines");
    ASSERT_NE(lines, nullptr);
    EXPECT_TRUE(lines->guide);
    std::size_t field = 0;
    for (const plot::Arrow& a : p.arrows) {
        if (a.head != 8) continue;  // the field's arrows (streamline heads are 9 px)
        ++field;
        // (q', v') = (v, -(g / L) sin q), g = 9.81, L = 1, m = 1
        const glm::dvec2 d = a.to - a.from;
        const glm::dvec2 r{a.from.y, -9.81 * std::sin(a.from.x)};
        EXPECT_NEAR(d.x * r.y - d.y * r.x, 0, 1e-9 * (1 + std::hypot(r.x, r.y)));
        EXPECT_GE(d.x * r.x + d.y * r.y, 0);
    }
    EXPECT_EQ(field, 169u);  // 13 x 13
}

TEST(PortraitFigures, AStillOfADrivenForceSaysItsFieldIsAtTimeZero) {
    // the same driven spring as a still: its field is drawn at t = 0, and a note says so; the
    // undriven spring's field (which does not move) has no such note
    const auto notes_of = [](const char* drive) {
        const std::string text = std::string(R"(
[figure]
width = 320
height = 240
[model]
k = 1
)") + drive + R"(
[initial]
q0 = 0.5
[sim]
schemes = ["rk4"]
dt = 0.01
duration = 1
[[panel]]
overlays = ["flow-field"]
x_limits = [-3, 3]
y_limits = [-3, 3]
)";
        const scene::Scene s = scene::parse_scene(text, "still.toml");
        const figure::SceneFigure f = figure::build_scene_figure(s, figure::simulate_scene(s));
        std::vector<std::string> out;
        for (const plot::Note& n : f.figure.panels.at(0).notes) out.push_back(n.text);
        return out;
    };
    EXPECT_THAT(notes_of("drive = { F0 = 2, Omega = 1 }"),
                ::testing::Contains("field at t = 0 (the force depends on t)"));
    EXPECT_THAT(notes_of(""),
                ::testing::Not(::testing::Contains(::testing::HasSubstr("field at"))));
}

TEST(PortraitFigures, AnimatedFieldOfADrivenForceIsTheFramesNotTheStarts) {
    // a driven undamped spring: (q', v') = (v, -q + 2 cos t), its nullcline v' = 0 the line
    // q = 2 cos t, at q = 2 at t = 0 and near q = -2 at t = 3
    constexpr const char* kDriven = R"(
[figure]
width = 320
height = 240
[model]
k = 1
drive = { F0 = 2, Omega = 1 }
[initial]
q0 = 0.5
[sim]
schemes = ["rk4"]
dt = 0.01
duration = 4
[[panel]]
overlays = ["flow-field", "nullclines", "streamlines"]
x_limits = [-3, 3]
y_limits = [-3, 3]
equal_aspect = false
[animation]
fps = 10
)";
    const scene::Scene s = scene::parse_scene(kDriven, "driven.toml");
    ASSERT_TRUE(s.animation);
    const std::vector<sim::BatchRun> cut =
        figure::runs_until(s, figure::simulate_scene(s, true), 3.0);
    const figure::Samples last(cut.at(0));
    const double t = static_cast<double>(last.step(last.last())) * last.dt();
    ASSERT_NEAR(t, 3.0, 1e-9);
    auto check = [](const plot::Panel& p, double at) {
        std::size_t field = 0;
        for (const plot::Arrow& a : p.arrows) {
            if (a.head != 8) continue;
            ++field;
            const glm::dvec2 d = a.to - a.from;
            const glm::dvec2 r{a.from.y, -a.from.x + 2 * std::cos(at)};
            EXPECT_NEAR(d.x * r.y - d.y * r.x, 0, 1e-9 * (1 + std::hypot(r.x, r.y))) << at;
            EXPECT_GE(d.x * r.x + d.y * r.y, 0) << at;
        }
        EXPECT_EQ(field, 169u);
        const plot::Series* f_zero = series_labelled(p, "nullcline \\dot{v} = 0");
        ASSERT_NE(f_zero, nullptr);
        ASSERT_FALSE(f_zero->points.empty());
        for (const glm::dvec2 x : f_zero->points)
            if (std::isfinite(x.x)) {
                EXPECT_NEAR(x.x, 2 * std::cos(at), 1e-6) << at;
            }
    };
    // the frame at t = 3 draws the field of t = 3 (cos 3 = -0.99), not the start's
    const figure::SceneFigure frame = figure::build_scene_figure(s, cut);
    check(frame.figure.panels.at(0), t);
    // the layer under the orbit is drawn anew each frame: every sample is kept
    EXPECT_EQ(figure::samples_needed_from(s, cut, 5), std::vector<std::size_t>(1, 0));
    // a still of the same runs draws the field at t = 0
    scene::Scene still = s;
    still.animation.reset();
    check(figure::build_scene_figure(still, cut).figure.panels.at(0), 0.0);
    // without the drive (an autonomous law) one field for every frame, drawn once: the frames
    // read only the samples from the layer's last piece on
    std::string text = kDriven;
    text.erase(text.find("drive = "), std::string("drive = { F0 = 2, Omega = 1 }").size());
    const scene::Scene free = scene::parse_scene(text, "free.toml");
    const std::vector<sim::BatchRun> free_cut =
        figure::runs_until(free, figure::simulate_scene(free, true), 3.0);
    EXPECT_NE(figure::samples_needed_from(free, free_cut, 5), std::vector<std::size_t>(1, 0));
}

}  // namespace
}  // namespace phasespace

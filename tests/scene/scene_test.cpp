#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.h"
#include "scene/scene.h"
#include "scene_test_util.h"

namespace phasespace {
namespace {

using scene::InitialKind;
using scene::Overlay;
using scene::PanelKind;
using scene::Repeat;
using scene::Theme;
using ::testing::ElementsAre;

TEST(Scene, FullExampleSetsEveryField) {
    const scene::Scene s = scene::load_scene(test::data_path("scenes/full.toml"));
    EXPECT_EQ(s.source, test::data_path("scenes/full.toml"));

    const scene::Figure& f = s.figure;
    EXPECT_EQ(f.title, "Damped ring, \\omega_0 = 10");
    EXPECT_EQ(f.subtitle, "q_0 = 0.5, \\Delta t = 0.02");
    EXPECT_EQ(f.width, 1600);
    EXPECT_EQ(f.height, 900);
    EXPECT_EQ(f.scale, 2.0f);
    EXPECT_EQ(f.theme, Theme::dark);
    EXPECT_EQ(f.samples, 4);
    EXPECT_EQ(f.rows, 2);
    EXPECT_EQ(f.columns, 3);
    EXPECT_TRUE(f.share_x);
    EXPECT_TRUE(f.share_y);
    EXPECT_EQ(f.output, "figures/ring.png");

    EXPECT_THAT(s.model.m, ElementsAre(1, 2));
    ASSERT_EQ(s.model.k.size(), 3u);  // log = [10, 1000, 3]
    EXPECT_DOUBLE_EQ(s.model.k[0], 10);
    EXPECT_DOUBLE_EQ(s.model.k[1], 100);
    EXPECT_DOUBLE_EQ(s.model.k[2], 1000);
    EXPECT_THAT(s.model.c, ElementsAre(0, 0.5));  // lin = [0, 0.5, 2]

    const scene::Initial& in = s.initial;
    EXPECT_EQ(in.kind, InitialKind::ring);
    EXPECT_EQ(in.q0, 0.5);
    EXPECT_EQ(in.v0, -0.25);
    EXPECT_EQ(in.n, 24u);
    EXPECT_EQ(in.radius, 0.1);
    EXPECT_EQ(in.radius_v, 0.75);

    EXPECT_THAT(s.sim.schemes,
                ElementsAre("rk4", "symplectic-euler", "tableau:1/2;0,1/2;0,0,1:1/6,1/3,1/3,1/6"));
    EXPECT_THAT(s.sim.dt, ElementsAre(0.02, 0.01));
    ASSERT_TRUE(s.sim.duration.has_value());
    EXPECT_EQ(*s.sim.duration, 3.0);
    EXPECT_EQ(s.sim.every, 5);
    EXPECT_EQ(s.sim.threads, 2);
    EXPECT_EQ(s.sim.memory_budget, std::size_t{512} << 20);

    ASSERT_EQ(s.panels.size(), 4u);
    const scene::Panel& phase = s.panels[0];
    EXPECT_EQ(phase.kind, PanelKind::phase);
    EXPECT_EQ(phase.repeat, Repeat::scheme_dt);
    EXPECT_EQ(phase.title, "{scheme}, \\Delta t = {dt}");
    EXPECT_THAT(phase.schemes, ElementsAre("symplectic-euler", "rk4"));
    EXPECT_THAT(phase.dt, ElementsAre(0.01));
    EXPECT_THAT(
        phase.overlays,
        ElementsAre(Overlay::exact, Overlay::modified_ellipse, Overlay::start_end, Overlay::arrows,
                    Overlay::flow_field, Overlay::area, Overlay::divergence));
    ASSERT_TRUE(phase.x_limits && phase.y_limits);
    EXPECT_THAT(*phase.x_limits, ElementsAre(-1, 1));
    EXPECT_THAT(*phase.y_limits, ElementsAre(-8.5, 8.5));
    EXPECT_FALSE(phase.equal_aspect);
    EXPECT_EQ(phase.x_label, "q [m]");
    EXPECT_EQ(phase.y_label, "\\dot{q} [m/s]");
    EXPECT_FALSE(phase.legend);

    const scene::Panel& energy = s.panels[1];
    EXPECT_EQ(energy.kind, PanelKind::energy);
    EXPECT_EQ(energy.repeat, Repeat::dt);
    EXPECT_TRUE(energy.log_y);
    EXPECT_THAT(energy.dt, ElementsAre(0.02));
    EXPECT_FALSE(energy.equal_aspect);  // the default of a non-phase panel
    EXPECT_TRUE(energy.legend);

    const scene::Panel& conv = s.panels[2];
    EXPECT_EQ(conv.kind, PanelKind::convergence);
    EXPECT_THAT(conv.schemes, ElementsAre("heun", "yoshida4"));  // need not be in sim.schemes
    EXPECT_TRUE(conv.log_y);
    EXPECT_EQ(conv.convergence_duration, 2.5);
    EXPECT_THAT(conv.convergence_dt, ElementsAre(0.0005, 0.05));
    EXPECT_EQ(conv.convergence_points, 12);

    const scene::Panel& stab = s.panels[3];
    EXPECT_EQ(stab.kind, PanelKind::stability);
    EXPECT_THAT(stab.schemes, ElementsAre("backward-euler"));
    EXPECT_TRUE(stab.equal_aspect);
}

TEST(Scene, AFileWithJustATableHeaderIsAllDefaults) {
    const scene::Scene s = scene::load_scene(test::data_path("scenes/defaults.toml"));
    scene::Scene defaults;
    defaults.source = test::data_path("scenes/defaults.toml");
    EXPECT_EQ(s, defaults);
    EXPECT_EQ(s.figure.width, 1920);
    EXPECT_THAT(s.model.k, ElementsAre(100));
    EXPECT_EQ(s.sim.steps, 1000);
    EXPECT_TRUE(s.panels.empty());
    // the default radius_v: 0.2 x sqrt(100 / 1)
    EXPECT_EQ(s.initial.radius_v, 2.0);
}

TEST(Scene, DefaultRadiusVMakesTheRingRoundInThePhasePortrait) {
    const scene::Scene s = scene::parse_scene(R"(
        [model]
        m = [4, 1]
        k = 25
        [initial]
        kind = "ring"
        n = 8
        radius = 0.3
    )",
                                              "ring.toml");
    // omega = sqrt(k/m) of the first spring = sqrt(25/4) = 2.5
    EXPECT_DOUBLE_EQ(s.initial.radius_v, 0.75);
    const auto states = scene::initial_states(s);
    ASSERT_EQ(states.size(), 8u);
    EXPECT_DOUBLE_EQ(states[0].q, 1.3);  // centre q0 = 1 + radius
    EXPECT_DOUBLE_EQ(states[0].v, 0);
    EXPECT_NEAR(states[2].q, 1, 1e-15);  // a quarter turn: centre + (0, radius_v)
    EXPECT_DOUBLE_EQ(states[2].v, 0.75);
    // exact flow: q = A cos(wt), v = -A w sin(wt); a round ring is (q, v / w) on a circle
    for (const auto& p : states) {
        EXPECT_NEAR(std::hypot(p.q - 1, p.v / 2.5), 0.3, 1e-15);
    }
}

TEST(Scene, RadiusVIsOnlyDerivedForRingsAndDisks) {
    // sqrt(k/m) overflows, but a grid has no radius_v to derive
    const scene::Scene s = scene::parse_scene(
        "[model]\nk = 1e300\nm = 1e-300\n[initial]\nkind = \"grid\"\n", "x.toml");
    EXPECT_EQ(s.initial.radius_v, scene::Initial{}.radius_v);
    EXPECT_EQ(test::error_of("[model]\nk = 1e300\nm = 1e-300\n[initial]\nkind = \"ring\"\n"),
              "x.toml:4:1: initial: radius x sqrt(k/m) of the first spring is not finite; give "
              "radius_v");
}

TEST(Scene, MakeEnsembleIsStatesTimesMTimesKTimesC) {
    const scene::Scene s = scene::parse_scene(R"(
        [model]
        m = [1, 2]
        k = [10, 20, 30]
        c = 0.1
        [initial]
        kind = "line"
        n = 3
        from = [0, 1]
        to = [2, -1]
    )",
                                              "line.toml");
    const sim::Ensemble e = scene::make_ensemble(s);
    ASSERT_EQ(e.size(), 3u * 2 * 3 * 1);
    // spring index = ((state * |m| + im) * |k| + ik) * |c| + ic
    const std::size_t i = (2 * 2 + 1) * 3 + 2;  // last state, m = 2, k = 30
    EXPECT_EQ(e.q[i], 2);
    EXPECT_EQ(e.v[i], -1);
    EXPECT_EQ(e.m[i], 2);
    EXPECT_EQ(e.k[i], 30);
    EXPECT_EQ(e.c[i], 0.1);
    EXPECT_EQ(e.q[(1 * 2) * 3], 1);  // the middle state of the line
    EXPECT_EQ(e.v[(1 * 2) * 3], 0);
}

TEST(Scene, EveryInitialKindGivesItsStates) {
    const auto states = [](const std::string& initial) {
        return scene::initial_states(scene::parse_scene("[initial]\n" + initial, "x.toml"));
    };
    const auto single = states("q0 = 0.25\nv0 = -3");
    ASSERT_EQ(single.size(), 1u);
    EXPECT_EQ(single[0].q, 0.25);
    EXPECT_EQ(single[0].v, -3);

    const auto grid =
        states("kind = \"grid\"\nnq = 3\nnv = 2\nq_range = [-1, 1]\nv_range = [0, 4]");
    ASSERT_EQ(grid.size(), 6u);
    EXPECT_EQ(grid[1].q, 0);  // q fastest
    EXPECT_EQ(grid[1].v, 0);
    EXPECT_EQ(grid[5].q, 1);
    EXPECT_EQ(grid[5].v, 4);

    const auto disk = states("kind = \"disk\"\nn = 50\nradius = 0.5\nradius_v = 0.5\nq0 = 0");
    ASSERT_EQ(disk.size(), 50u);
    for (const auto& p : disk) EXPECT_LE(std::hypot(p.q, p.v), 0.5);

    const auto random = states("kind = \"random\"\nn = 100\nseed = 42\nq_range = [2, 3]");
    const auto again = states("kind = \"random\"\nn = 100\nseed = 42\nq_range = [2, 3]");
    ASSERT_EQ(random.size(), 100u);
    for (std::size_t i = 0; i < random.size(); ++i) {
        EXPECT_GE(random[i].q, 2);
        EXPECT_LT(random[i].q, 3);
        EXPECT_EQ(random[i].q, again[i].q);
    }
    EXPECT_NE(states("kind = \"random\"\nn = 1\nseed = 43")[0].q, random[0].q);
}

TEST(Scene, RunParamsTakeStepsFromDuration) {
    const scene::Scene s = scene::parse_scene(R"(
        [sim]
        dt = [0.1, 0.03]
        duration = 2
        every = 3
        threads = 5
        memory_budget = 268435456
    )",
                                              "x.toml");
    const sim::RunParams a = scene::run_params(s, 0.1);
    EXPECT_EQ(a.dt, 0.1);
    EXPECT_EQ(a.steps, 20);
    EXPECT_EQ(a.every, 3);
    EXPECT_EQ(a.threads, 5);
    EXPECT_EQ(a.memory_budget, 268435456u);
    EXPECT_EQ(scene::run_params(s, 0.03).steps, 67);  // round(66.67)

    const scene::Scene fixed = scene::parse_scene("[sim]\nsteps = 250\ndt = 0.5", "x.toml");
    EXPECT_EQ(scene::run_params(fixed, 0.5).steps, 250);
    EXPECT_EQ(scene::run_params(fixed, 0.5).dt, 0.5);
}

TEST(Scene, SchemeListsByName) {
    const auto schemes = [](const std::string& value) {
        return scene::parse_scene("[sim]\nschemes = " + value, "x.toml").sim.schemes;
    };
    EXPECT_THAT(schemes("\"lecture\""),
                ElementsAre("forward-euler", "heun", "rk4", "backward-euler", "symplectic-euler"));
    EXPECT_EQ(schemes("\"all\"").size(), 13u);
    EXPECT_THAT(schemes("\"rk4,heun\""), ElementsAre("rk4", "heun"));
    EXPECT_THAT(schemes("[\"velocity-verlet\"]"), ElementsAre("velocity-verlet"));
}

TEST(Scene, MemoryBudgetTakesSizes) {
    const auto budget = [](const std::string& value) {
        return scene::parse_scene("[sim]\nmemory_budget = " + value, "x.toml").sim.memory_budget;
    };
    EXPECT_EQ(budget("\"2G\""), std::size_t{2} << 30);
    EXPECT_EQ(budget("\"1.5GiB\""), std::size_t{3} << 29);
    // (a still of the default 1920 x 1080 figure is estimated at about 70 MiB: scene/cost.h)
    EXPECT_EQ(budget("\"128M\""), std::size_t{128} << 20);
    EXPECT_EQ(budget("123456789"), 123456789u);
}

TEST(Scene, EqualAspectDefaultsByPanelKind) {
    const scene::Scene s = scene::parse_scene(R"(
        [[panel]]
        [[panel]]
        kind = "position"
        [[panel]]
        kind = "energy"
        equal_aspect = true
    )",
                                              "x.toml");
    ASSERT_EQ(s.panels.size(), 3u);
    EXPECT_EQ(s.panels[0].kind, PanelKind::phase);
    EXPECT_TRUE(s.panels[0].equal_aspect);
    EXPECT_FALSE(s.panels[1].equal_aspect);
    EXPECT_TRUE(s.panels[2].equal_aspect);
}

// ---------------------------------------------------------------------------------------------
// Overrides

TEST(SceneOverrides, SetValuesBeforeConversion) {
    const scene::Scene s = scene::parse_scene(
        "[sim]\ndt = 0.01\n[figure]\ntitle = \"file\"\n", "x.toml",
        {"sim.dt=0.05", "sim.schemes=[\"rk4\"]", "figure.title=\"x\"",
         "model.k={ lin = [1, 10, 5] }", "figure.theme=dark", "figure.subtitle = two words"});
    EXPECT_THAT(s.sim.dt, ElementsAre(0.05));
    EXPECT_THAT(s.sim.schemes, ElementsAre("rk4"));
    EXPECT_EQ(s.figure.title, "x");
    EXPECT_THAT(s.model.k, ElementsAre(1, 3.25, 5.5, 7.75, 10));  // [model] created
    EXPECT_EQ(s.figure.theme, Theme::dark);                       // a bare word is a string
    EXPECT_EQ(s.figure.subtitle, "two words");
}

TEST(SceneOverrides, ReplaceARangeTableWhole) {
    const scene::Scene s = scene::parse_scene("[model]\nk = { log = [1, 100, 3] }\n", "x.toml",
                                              {"model.k={ lin = [1, 3, 3] }"});
    EXPECT_THAT(s.model.k, ElementsAre(1, 2, 3));
}

TEST(SceneOverrides, IndexIntoThePanelArray) {
    const std::string text = "[[panel]]\nkind = \"phase\"\n[[panel]]\nkind = \"phase\"\n";
    const scene::Scene s =
        scene::parse_scene(text, "x.toml", {"panel.1.kind=energy", "panel[0].title=first"});
    ASSERT_EQ(s.panels.size(), 2u);
    EXPECT_EQ(s.panels[0].kind, PanelKind::phase);
    EXPECT_EQ(s.panels[0].title, "first");
    EXPECT_EQ(s.panels[1].kind, PanelKind::energy);
    EXPECT_FALSE(s.panels[1].equal_aspect);  // defaulted by the overridden kind

    // one past the end appends a panel; a missing array is created
    EXPECT_EQ(scene::parse_scene(text, "x.toml", {"panel.2.kind=position"}).panels.size(), 3u);
    const scene::Scene fresh = scene::parse_scene("", "x.toml", {"panel.0.kind=energy"});
    ASSERT_EQ(fresh.panels.size(), 1u);
    EXPECT_EQ(fresh.panels[0].kind, PanelKind::energy);
}

TEST(SceneOverrides, BadOverridesSayWhichOne) {
    EXPECT_EQ(test::error_of("", {"sim.dt=abc"}),
              "--set sim.dt=abc: sim.dt: expected a number or an array of numbers, got a string");
    EXPECT_EQ(test::error_of("", {"sim.dt=-1"}), "--set sim.dt=-1: sim.dt: must be > 0, got -1");
    EXPECT_EQ(test::error_of("", {"sim.dt"}), "--set sim.dt: expected key.path=value");
    EXPECT_EQ(test::error_of("", {"sim..dt=1"}), "--set sim..dt=1: empty key in 'sim..dt'");
    EXPECT_EQ(test::error_of("[figure]\ntitle = \"t\"\n", {"figure.title.x=1"}),
              "--set figure.title.x=1: figure.title is a string, not a table");
    EXPECT_EQ(test::error_of("[[panel]]\n", {"panel.3.kind=energy"}),
              "--set panel.3.kind=energy: panel has 1 entries; index 3 is past the end");
    EXPECT_EQ(test::error_of("", {"sim.stepz=10"}),
              "--set sim.stepz=10: sim.stepz: unknown key (allowed in [sim]: schemes, dt, steps, "
              "duration, every, threads, memory_budget, work_budget, output_budget, "
              "newton_tolerance, newton_iterations)");
    // the file's own errors keep their place
    EXPECT_EQ(test::error_of("[sim]\nsteps = 10\n", {"sim.duration=2"}),
              "x.toml:1:1: sim: steps and duration contradict each other; give one of them");
}

// ---------------------------------------------------------------------------------------------
// Round trip

TEST(SceneRoundTrip, ToTomlParsesBackToTheSameScene) {
    const scene::Scene full = scene::load_scene(test::data_path("scenes/full.toml"));
    const std::string text = scene::to_toml(full);
    EXPECT_EQ(scene::parse_scene(text, full.source), full) << text;
    // and writing it again gives the same text
    EXPECT_EQ(scene::to_toml(scene::parse_scene(text, full.source)), text);

    const scene::Scene defaults = scene::parse_scene("", "d.toml");
    EXPECT_EQ(scene::parse_scene(scene::to_toml(defaults), "d.toml"), defaults);
}

TEST(SceneAnimation, AbsentTableMeansNoAnimationAndAnEmptyTableTheDefaults) {
    EXPECT_FALSE(scene::parse_scene("", "a.toml").animation);
    const scene::Scene s = scene::parse_scene("[animation]\n", "a.toml");
    ASSERT_TRUE(s.animation);
    EXPECT_EQ(s.animation->fps, 30);
    EXPECT_EQ(s.animation->time_scale, 1);
    EXPECT_FALSE(s.animation->duration);
    EXPECT_FALSE(s.animation->frames);
    EXPECT_FALSE(s.animation->trail);
    EXPECT_TRUE(s.animation->markers);
    EXPECT_TRUE(s.animation->label);
}

TEST(SceneAnimation, EveryKeyIsReadAndWrittenBack) {
    const scene::Scene s = scene::parse_scene(
        "[animation]\nfps = 24\nframes = 90\ntime_scale = 0.5\ntrail = 1.5\nmarkers = "
        "false\nlabel = false\n",
        "a.toml");
    ASSERT_TRUE(s.animation);
    EXPECT_EQ(s.animation->fps, 24);
    EXPECT_EQ(s.animation->frames, 90);
    EXPECT_EQ(s.animation->time_scale, 0.5);
    EXPECT_EQ(s.animation->trail, 1.5);
    EXPECT_FALSE(s.animation->markers);
    EXPECT_FALSE(s.animation->label);
    EXPECT_EQ(scene::parse_scene(scene::to_toml(s), "a.toml"), s) << scene::to_toml(s);
    const scene::Scene d = scene::parse_scene("[animation]\nduration = 2.5\n", "a.toml");
    EXPECT_EQ(d.animation->duration, 2.5);
    EXPECT_EQ(scene::parse_scene(scene::to_toml(d), "a.toml"), d) << scene::to_toml(d);
    // --set creates the table
    EXPECT_EQ(scene::parse_scene("", "a.toml", {"animation.fps=12"}).animation->fps, 12);
}

TEST(SceneRoundTrip, EveryKindAndAwkwardValuesSurvive) {
    for (const char* initial :
         {"kind = \"single\"\nq0 = 0.1\nv0 = 1e-300", "kind = \"disk\"\nn = 7\nradius = 1e-7",
          "kind = \"grid\"\nnq = 4\nnv = 3\nq_range = [-0.3, 0.7]\nv_range = [1, 1]",
          "kind = \"line\"\nn = 5\nfrom = [0.1, 0.2]\nto = [-3, 4]",
          "kind = \"random\"\nn = 9\nseed = 18446744073709551\nv_range = [-2, 2]"}) {
        const std::string text = std::string(
                                     "[figure]\ntitle = \"a \\\"quoted\\\" \\\\dot{q}\\n"
                                     "line\\u0001\"\nscale = 1.1\n") +
                                 "[model]\nk = [0.1, 3.3333333333333335, 1e22]\n"
                                 "[sim]\ndt = 0.001\nsteps = 7\n[initial]\n" +
                                 initial;
        const scene::Scene s = scene::parse_scene(text, "a.toml");
        EXPECT_EQ(scene::parse_scene(scene::to_toml(s), "a.toml"), s) << scene::to_toml(s);
    }
}

TEST(SceneDocs, TheReferenceExampleIsAValidScene) {
    std::ifstream in(std::string(PHASESPACE_SOURCE_DIR) + "/assets/docs/scene-format.md");
    ASSERT_TRUE(in) << "assets/docs/scene-format.md";
    std::stringstream doc;
    doc << in.rdbuf();
    // the first ```toml block that says it is the complete example
    const std::string text = doc.str();
    const std::size_t marker = text.find("```toml\n# complete example");
    ASSERT_NE(marker, std::string::npos);
    const std::size_t begin = marker + 8, end = text.find("```", begin);
    const scene::Scene s = scene::parse_scene(text.substr(begin, end - begin), "example.toml");
    EXPECT_FALSE(s.panels.empty());
    EXPECT_EQ(scene::parse_scene(scene::to_toml(s), "example.toml"), s);
}

}  // namespace
}  // namespace phasespace

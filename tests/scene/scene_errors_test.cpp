#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "scene_test_util.h"

namespace phasespace {
namespace {

using test::error_of;
using test::file_error_of;
using ::testing::HasSubstr;
using ::testing::StartsWith;

TEST(SceneErrors, SyntaxErrorsGiveTomlsDescriptionAndPlace) {
    EXPECT_EQ(error_of("[figure]\nwidth = = 3\n"),
              "x.toml:2:9: Error while parsing value: could not determine value type");
    EXPECT_THAT(error_of("[sim]\ndt = 0.1\n[sim]\n"), StartsWith("x.toml:3:"));
    EXPECT_THAT(error_of("[sim]\ndt = 0.1\n[sim]\n"), HasSubstr("sim"));
}

TEST(SceneErrors, UnknownKeysAndTablesListWhatIsAllowed) {
    EXPECT_EQ(error_of("[figure]\nwidht = 100\n"),
              "x.toml:2:1: figure.widht: unknown key (allowed in [figure]: title, subtitle, width, "
              "height, scale, theme, samples, rows, columns, share_x, share_y, output, size, dpi, "
              "format)");
    EXPECT_EQ(error_of("\n[camera]\nfov = 3\n"),
              "x.toml:2:2: camera: unknown table (allowed at the top level: [figure], [model], "
              "[initial], [sim], [[panel]], [animation])");
    EXPECT_EQ(error_of("title = \"x\"\n"),
              "x.toml:1:1: title: unknown key (allowed at the top level: [figure], [model], "
              "[initial], [sim], [[panel]], [animation])");
    EXPECT_EQ(error_of("[model]\nk = { lin = [1, 2, 3], step = 1 }\n"),
              "x.toml:2:24: model.k.step: unknown key (allowed in model.k: lin, log)");
    EXPECT_EQ(
        error_of("[[panel]]\nkind = \"phase\"\n[[panel]]\nlimits = [0, 1]\n"),
        "x.toml:4:1: panel[1].limits: unknown key (allowed in [[panel]]: kind, repeat, "
        "title, schemes, dt, overlays, x_limits, y_limits, equal_aspect, log_y, x_label, "
        "y_label, legend, raster, draw, window, color_by, density_scale, density, wrap_angle, "
        "convergence_duration, convergence_dt, convergence_points, omega_dt)");
    EXPECT_EQ(error_of("[initial]\nradius_q = 1\n"),
              "x.toml:2:1: initial.radius_q: unknown key (allowed in [initial]: kind, q0, v0, n, "
              "radius, radius_v, nq, nv, q_range, v_range, from, to, seed)");
}

TEST(SceneErrors, WrongTypesNameTheExpectedType) {
    EXPECT_EQ(error_of("[figure]\nwidth = 1920.0\n"),
              "x.toml:2:9: figure.width: expected an integer, got a floating-point number");
    EXPECT_EQ(error_of("[figure]\ntitle = 3\n"),
              "x.toml:2:9: figure.title: expected a string, got an integer");
    EXPECT_EQ(error_of("[figure]\nshare_x = \"yes\"\n"),
              "x.toml:2:11: figure.share_x: expected a boolean (true or false), got a string");
    EXPECT_EQ(error_of("figure = 3\n"), "x.toml:1:10: figure: expected a table, got an integer");
    EXPECT_EQ(error_of("[model]\nm = \"heavy\"\n"),
              "x.toml:2:5: model.m: expected a number, an array of numbers or a table { lin = "
              "[a, b, n] } / { log = [a, b, n] }, got a string");
    EXPECT_EQ(error_of("[model]\nk = [1, \"2\"]\n"),
              "x.toml:2:9: model.k[1]: expected a number, got a string");
    EXPECT_EQ(error_of("[sim]\nschemes = 4\n"),
              "x.toml:2:11: sim.schemes: expected an array of scheme names, \"lecture\" or "
              "\"all\", got an integer");
    EXPECT_EQ(error_of("[panel]\nkind = \"phase\"\n"),
              "x.toml:1:1: panel: expected an array of tables ([[panel]]), got a table");
    EXPECT_EQ(error_of("[initial]\nkind = \"line\"\nfrom = [1, 2, 3]\n"),
              "x.toml:3:8: initial.from: expected an array of two numbers [q, v], got an array "
              "of 3");
    EXPECT_EQ(error_of("[sim]\nsteps = 2024-01-01\n"),
              "x.toml:2:9: sim.steps: expected an integer, got a date");
    EXPECT_EQ(error_of("[figure]\ntheme = \"sepia\"\n"),
              "x.toml:2:9: figure.theme: expected one of \"light\", \"dark\", "
              "\"transparent-light\", \"transparent-dark\" or \"transparent\", got \"sepia\"");
    EXPECT_EQ(error_of("[sim]\nmemory_budget = \"lots\"\n"),
              "x.toml:2:17: sim.memory_budget: expected a positive size such as 2147483648, "
              "\"512M\" or \"2G\"");
}

TEST(SceneErrors, OutOfRangeValuesSayTheRange) {
    EXPECT_EQ(error_of("[figure]\nwidth = 100000\n"),
              "x.toml:2:9: figure.width: must be between 16 and 16384 px, got 100000");
    EXPECT_EQ(error_of("[figure]\nheight = 8\n"),
              "x.toml:2:10: figure.height: must be between 16 and 16384 px, got 8");
    EXPECT_EQ(error_of("[figure]\nscale = 10\n"),
              "x.toml:2:9: figure.scale: must be between 0.25 and 8, got 10");
    EXPECT_EQ(error_of("[figure]\nwidth = 9000\nscale = 2\n"),
              "x.toml:3:9: figure.scale: width x scale and height x scale must be <= 16384 px, "
              "got 18000 x 2160 px");
    EXPECT_EQ(error_of("[figure]\nsamples = 2\n"),
              "x.toml:2:11: figure.samples: must be 1 or 4, got 2");
    EXPECT_EQ(error_of("[figure]\nrows = -1\n"),
              "x.toml:2:8: figure.rows: must be between 0 and 64, got -1");
    EXPECT_EQ(error_of("[model]\nm = [1, 0]\n"), "x.toml:2:9: model.m[1]: must be > 0, got 0");
    EXPECT_EQ(error_of("[model]\nc = -0.5\n"), "x.toml:2:5: model.c: must be >= 0, got -0.5");
    EXPECT_EQ(error_of("[model]\nk = []\n"), "x.toml:2:5: model.k: must not be empty");
    EXPECT_EQ(error_of("[model]\nk = { log = [0, 10, 3] }\n"),
              "x.toml:2:14: model.k.log[0]: must be > 0, got 0");
    EXPECT_EQ(error_of("[model]\nk = { lin = [1, 10, 0] }\n"),
              "x.toml:2:21: model.k.lin[2]: must be between 1 and 1048576, got 0");
    EXPECT_EQ(error_of("[model]\nk = { }\n"),
              "x.toml:2:5: model.k: expected exactly one of { lin = [a, b, n] } or { log = [a, "
              "b, n] }");
    EXPECT_EQ(error_of("[sim]\ndt = 0\n"), "x.toml:2:6: sim.dt: must be > 0, got 0");
    EXPECT_EQ(error_of("[sim]\ndt = [0.1, 0.2, 0.1]\n"),
              "x.toml:2:17: sim.dt[2]: dt = 0.1 is listed twice");
    EXPECT_EQ(error_of("[sim]\nsteps = -5\n"), "x.toml:2:9: sim.steps: must be >= 0, got -5");
    EXPECT_EQ(error_of("[sim]\nevery = 0\n"), "x.toml:2:9: sim.every: must be >= 1, got 0");
    EXPECT_EQ(error_of("[sim]\nthreads = 5000\n"),
              "x.toml:2:11: sim.threads: must be between 0 and 4096, got 5000");
    EXPECT_EQ(error_of("[sim]\nduration = 1e20\ndt = 1e-10\n"),
              "x.toml:2:12: sim.duration: duration / dt = 1e+30 steps is too many (at most 1e15)");
    EXPECT_EQ(error_of("[initial]\nkind = \"ring\"\nradius = -1\n"),
              "x.toml:3:10: initial.radius: must be >= 0, got -1");
    EXPECT_EQ(error_of("[initial]\nkind = \"random\"\nseed = -1\n"),
              "x.toml:3:8: initial.seed: must be >= 0, got -1");
    EXPECT_EQ(error_of("[initial]\nkind = \"grid\"\nq_range = [1, -1]\n"),
              "x.toml:3:11: initial.q_range: expected [min, max] with min <= max, got [1, -1]");
    EXPECT_EQ(error_of("[[panel]]\nx_limits = [0, 0]\n"),
              "x.toml:2:12: panel[0].x_limits: expected [min, max] with min < max, got [0, 0]");
    EXPECT_EQ(error_of("[[panel]]\nkind = \"convergence\"\nconvergence_dt = [0, 0.1]\n"),
              "x.toml:3:18: panel[0].convergence_dt: expected [min, max] with 0 < min < max, got "
              "min = 0");
    EXPECT_EQ(error_of("[[panel]]\nkind = \"convergence\"\nconvergence_points = 65\n"),
              "x.toml:3:22: panel[0].convergence_points: must be between 2 and 64, got 65");
}

TEST(SceneErrors, NonFiniteLiteralsAreRejected) {
    EXPECT_EQ(error_of("[model]\nk = nan\n"), "x.toml:2:5: model.k: must be finite, got nan");
    EXPECT_EQ(error_of("[model]\nm = [1, inf]\n"),
              "x.toml:2:9: model.m[1]: must be finite, got inf");
    EXPECT_EQ(error_of("[sim]\ndt = -inf\n"), "x.toml:2:6: sim.dt: must be finite, got -inf");
    EXPECT_EQ(error_of("[initial]\nq0 = nan\n"), "x.toml:2:6: initial.q0: must be finite, got nan");
    EXPECT_EQ(error_of("[[panel]]\ny_limits = [-inf, 1]\n"),
              "x.toml:2:13: panel[0].y_limits[0]: must be finite, got -inf");
    EXPECT_EQ(error_of("[figure]\nscale = nan\n"),
              "x.toml:2:9: figure.scale: must be finite, got nan");
}

TEST(SceneErrors, ContradictionsPointAtTheTable) {
    EXPECT_EQ(error_of("\n\n[sim]\nsteps = 100\nduration = 2.0\n"),
              "x.toml:3:1: sim: steps and duration contradict each other; give one of them");
}

TEST(SceneErrors, KeysOfAnotherInitialKindAreMisuse) {
    EXPECT_EQ(error_of("[initial]\nkind = \"ring\"\nnq = 4\n"),
              "x.toml:3:1: initial.nq: only used with kind = \"grid\", not with kind = \"ring\"");
    EXPECT_EQ(error_of("[initial]\nseed = 4\n"),
              "x.toml:2:1: initial.seed: only used with kind = \"random\", not with kind = "
              "\"single\"");
    EXPECT_EQ(error_of("[initial]\nkind = \"line\"\nq_range = [0, 1]\n"),
              "x.toml:3:1: initial.q_range: only used with kind = \"grid\" or \"random\", not with "
              "kind = \"line\"");
    EXPECT_EQ(error_of("[initial]\nkind = \"single\"\nn = 3\n"),
              "x.toml:3:1: initial.n: only used with kind = \"ring\", \"disk\", \"line\" or "
              "\"random\", not with kind = \"single\"");
    EXPECT_EQ(error_of("[[panel]]\nkind = \"phase\"\nlog_y = true\n"),
              "x.toml:3:9: panel[0].log_y: only used with kind = \"energy\" or \"convergence\", "
              "not with kind = \"phase\"");
    EXPECT_EQ(error_of("[[panel]]\nkind = \"energy\"\nconvergence_points = 4\n"),
              "x.toml:3:22: panel[0].convergence_points: only used with kind = \"convergence\", "
              "not with kind = \"energy\"");
}

TEST(SceneErrors, SchemesAreCheckedByTheRegistry) {
    EXPECT_THAT(error_of("[sim]\nschemes = [\"rk4\", \"rk5\"]\n"),
                StartsWith("x.toml:2:19: sim.schemes[1]: unknown scheme 'rk5' (known: "
                           "forward-euler, heun, rk4,"));
    EXPECT_EQ(error_of("[sim]\nschemes = [\"rk4\", \"rk4\"]\n"),
              "x.toml:2:19: sim.schemes[1]: scheme 'rk4' is listed twice");
    EXPECT_EQ(error_of("[sim]\nschemes = []\n"),
              "x.toml:2:11: sim.schemes: must name at least one scheme");
    EXPECT_THAT(error_of("[sim]\nschemes = [\"tableau:x\"]\n"),
                StartsWith("x.toml:2:12: sim.schemes[0]: "));
    EXPECT_EQ(error_of("[sim]\nschemes = [\"rk4\"]\n[[panel]]\nschemes = [\"heun\"]\n"),
              "x.toml:4:12: panel[0].schemes[0]: scheme 'heun' is not in sim.schemes (rk4)");
    // stability and convergence panels may name any scheme, but a real one
    EXPECT_EQ(error_of("[sim]\nschemes = [\"rk4\"]\n[[panel]]\nkind = \"stability\"\n"
                       "schemes = [\"heun\"]\n"),
              "");
    EXPECT_THAT(error_of("[[panel]]\nkind = \"convergence\"\nschemes = [\"rk9\"]\n"),
                StartsWith("x.toml:3:12: panel[0].schemes[0]: unknown scheme 'rk9'"));
    EXPECT_EQ(error_of("[[panel]]\nschemes = []\n"),
              "x.toml:2:11: panel[0].schemes: must name at least one scheme (leave it out for all "
              "of sim.schemes)");
    EXPECT_EQ(error_of("[sim]\ndt = [0.1, 0.2]\n[[panel]]\ndt = [0.2, 0.3]\n"),
              "x.toml:4:12: panel[0].dt[1]: dt = 0.3 is not in sim.dt (0.1, 0.2)");
}

TEST(SceneErrors, PortraitOverlaysNeedWhatTheForceLawGives) {
    // levels and separatrices: a force of q alone
    EXPECT_EQ(error_of("[model]\nforce = \"van-der-pol\"\n[[panel]]\noverlays = "
                       "[\"equilibria\", \"levels\"]\n"),
              "x.toml:4:27: panel[0].overlays[1]: \"levels\" needs a force of q alone (an "
              "energy), but force \"van-der-pol\" depends on v");
    EXPECT_EQ(error_of("[model]\nforce = \"-k*q + 0.1*cos(t)\"\n[[panel]]\noverlays = "
                       "[\"separatrices\"]\n"),
              "x.toml:4:13: panel[0].overlays[0]: \"separatrices\" needs a force of q alone (an "
              "energy), but force \"-k*q + 0.1*cos(t)\" depends on t");
    // a damped preset keeps its undamped energy levels
    EXPECT_EQ(error_of("[model]\nforce = \"pendulum\"\nc = 0.5\n[[panel]]\noverlays = "
                       "[\"levels\", \"separatrices\"]\n"),
              "");
    EXPECT_EQ(error_of("[model]\ndrive = { F0 = 1, Omega = 2 }\n[[panel]]\noverlays = "
                       "[\"equilibria\"]\n"),
              "x.toml:4:13: panel[0].overlays[0]: \"equilibria\" needs a force without t (no "
              "rest points), but force \"linear\" depends on t");
    EXPECT_EQ(error_of("[model]\nforce = \"duffing\"\n[[panel]]\noverlays = [\"poincare\"]\n"),
              "x.toml:4:13: panel[0].overlays[0]: \"poincare\" needs a driven force (drive = { "
              "F0, Omega }, or an expression of t with a parameter Omega), not force \"duffing\"");
    EXPECT_EQ(error_of("[model]\ndrive = { F0 = 1, Omega = 2 }\n[[panel]]\noverlays = "
                       "[\"poincare\", \"reference\", \"nullclines\", \"streamlines\"]\n"),
              "");
    EXPECT_EQ(error_of("[[panel]]\nkind = \"energy\"\noverlays = [\"nullclines\"]\n"),
              "x.toml:3:13: panel[0].overlays[0]: \"nullclines\" is only drawn on phase panels, "
              "not on kind = \"energy\"");
    EXPECT_EQ(error_of("[[panel]]\nkind = \"energy\"\nwrap_angle = true\n"),
              "x.toml:3:14: panel[0].wrap_angle: only used with kind = \"phase\", not with kind = "
              "\"energy\"");
}

TEST(SceneErrors, OverlaysMustFitThePanelAndEnsemble) {
    EXPECT_EQ(error_of("[[panel]]\noverlays = [\"exact\", \"halo\"]\n"),
              "x.toml:2:22: panel[0].overlays[1]: expected one of \"exact\", \"modified-ellipse\", "
              "\"start-end\", \"arrows\", \"flow-field\", \"area\", \"divergence\", "
              "\"energy-sketch\", \"equilibria\", \"nullclines\", \"streamlines\", \"levels\", "
              "\"separatrices\", \"reference\", \"poincare\" or \"final-states\", got \"halo\"");
    EXPECT_EQ(error_of("[[panel]]\noverlays = [\"area\"]\n"),
              "x.toml:2:13: panel[0].overlays[0]: \"area\" needs a ring or disk ensemble "
              "(initial.kind = \"ring\" or \"disk\")");
    EXPECT_EQ(error_of("[initial]\nkind = \"disk\"\nn = 10\n[[panel]]\noverlays = [\"area\"]\n"),
              "");
    // on energy panels it is the modified energy over time; not on position panels
    EXPECT_EQ(error_of("[[panel]]\nkind = \"energy\"\noverlays = [\"modified-ellipse\"]\n"), "");
    EXPECT_EQ(error_of("[[panel]]\nkind = \"position\"\noverlays = [\"modified-ellipse\"]\n"),
              "x.toml:3:13: panel[0].overlays[0]: \"modified-ellipse\" is only drawn on phase "
              "and energy panels, not on kind = \"position\"");
    EXPECT_EQ(error_of("[[panel]]\nkind = \"energy\"\noverlays = [\"energy-sketch\"]\n"),
              "x.toml:3:13: panel[0].overlays[0]: \"energy-sketch\" is only drawn on phase "
              "panels, not on kind = \"energy\"");
    EXPECT_EQ(error_of("[[panel]]\nkind = \"energy\"\nwindow = \"orbits\"\n"),
              "x.toml:3:10: panel[0].window: only used with kind = \"phase\", not with kind = "
              "\"energy\"");
    EXPECT_EQ(error_of("[[panel]]\ndraw = \"dots\"\n"),
              "x.toml:2:8: panel[0].draw: expected one of \"auto\", \"lines\", \"markers\", "
              "\"both\" or \"density\", got \"dots\"");
    // density: phase panels only; density_scale only with it
    EXPECT_EQ(error_of("[[panel]]\nkind = \"energy\"\ndraw = \"density\"\n"),
              "x.toml:3:8: panel[0].draw: \"density\" is only drawn on phase panels, not on kind "
              "= \"energy\"");
    EXPECT_EQ(error_of("[[panel]]\ndensity_scale = \"log\"\n"),
              "x.toml:2:17: panel[0].density_scale: only used with draw = \"density\"");
    EXPECT_EQ(error_of("[[panel]]\ndraw = \"density\"\ndensity_scale = \"cubic\"\n"),
              "x.toml:3:17: panel[0].density_scale: expected one of \"log\" or \"linear\", got "
              "\"cubic\"");
    EXPECT_EQ(error_of("[[panel]]\ndraw = \"density\"\ndensity_scale = \"linear\"\n"), "");
    // density = "states" | "time": only with draw = "density"
    EXPECT_EQ(error_of("[[panel]]\ndensity = \"time\"\n"),
              "x.toml:2:11: panel[0].density: only used with draw = \"density\"");
    EXPECT_EQ(error_of("[[panel]]\ndraw = \"density\"\ndensity = \"orbits\"\n"),
              "x.toml:3:11: panel[0].density: expected one of \"states\" or \"time\", got "
              "\"orbits\"");
    EXPECT_EQ(error_of("[[panel]]\ndraw = \"density\"\ndensity = \"time\"\n"), "");
    EXPECT_EQ(error_of("[[panel]]\noverlays = [\"exact\", \"exact\"]\n"),
              "x.toml:2:22: panel[0].overlays[1]: overlay \"exact\" is listed twice");
}

TEST(SceneErrors, OutputNamesStayInTheOutputFolder) {
    EXPECT_EQ(error_of("[figure]\noutput = \"../up.png\"\n"),
              "x.toml:2:10: figure.output: must stay inside the output folder (no '..' in "
              "\"../up.png\")");
    EXPECT_EQ(error_of("[figure]\noutput = \"a/../../b.png\"\n"),
              "x.toml:2:10: figure.output: must stay inside the output folder (no '..' in "
              "\"a/../../b.png\")");
    EXPECT_EQ(error_of("[figure]\noutput = \"/tmp/a.png\"\n"),
              "x.toml:2:10: figure.output: must be a file name in the output folder, not an "
              "absolute path");
    EXPECT_EQ(error_of("[figure]\noutput = \"plot.jpg\"\n"),
              "x.toml:2:10: figure.output: expected a file name ending in .png, .pdf or .svg, got "
              "\"plot.jpg\"");
    EXPECT_EQ(error_of("[figure]\noutput = \"sub/dir/a..b.png\"\n"), "");
}

TEST(SceneErrors, HugeSizesAreRejectedBeforeAnythingIsAllocated) {
    EXPECT_EQ(error_of("[initial]\nkind=\"grid\"\nnq=100000\nnv=100000\n"),
              "x.toml:1:1: initial: a grid of nq x nv = 100000 x 100000 = 10000000000 states is "
              "over the limit of 134217728 (2^27)");
    EXPECT_EQ(error_of("[initial]\nkind = \"ring\"\nn = 1000000000\n"),
              "x.toml:3:5: initial.n: must be between 1 and 134217728, got 1000000000");
    EXPECT_EQ(error_of("[model]\nk = { lin = [1, 2, 100000000] }\n"),
              "x.toml:2:20: model.k.lin[2]: must be between 1 and 1048576, got 100000000");
    // within each limit, but the ensemble is over the budget
    EXPECT_EQ(error_of("[model]\nk = { lin = [1, 2, 1000] }\nm = { lin = [1, 2, 1000] }\n"
                       "[initial]\nkind = \"grid\"\nnq = 100\nnv = 100\n"),
              "x.toml:4:1: initial: an ensemble of 10000000000 springs (initial states x m x k x "
              "c) needs 373 GiB, over the memory budget of 2 GiB; use fewer initial states or "
              "parameter values, or raise sim.memory_budget");
}

TEST(SceneErrors, TrajectoryBudgetIsCheckedOverAllRuns) {
    // one run: 64 springs (a whole tile) x 1000001 samples x 16 bytes = 977 MiB > 512 MiB
    EXPECT_EQ(error_of("[sim]\nsteps = 1000000\nmemory_budget = \"512M\"\n"),
              "x.toml:1:1: sim: recording 1 springs x 1000001 samples needs 977 MiB, over the "
              "memory budget of 512 MiB; record every n-th step (sim.every), or use fewer steps or "
              "springs, or raise the budget (sim.memory_budget) (at dt = 0.01)");
    // each run fits, the five runs together do not: 5 x 64 x 200001 x 16 = 977 MiB > 512 MiB
    EXPECT_EQ(error_of("[sim]\nsteps = 200000\nmemory_budget = \"512M\"\n"),
              "x.toml:1:1: sim: the 5 runs (schemes x dt) need 977 MiB for their trajectories, "
              "over the memory budget of 512 MiB; record every n-th step (sim.every), use fewer "
              "runs, steps or springs, or raise sim.memory_budget");
    EXPECT_EQ(error_of("[sim]\nsteps = 200000\nevery = 10\nmemory_budget = \"512M\"\n"), "");
}

TEST(SceneErrors, StatesThatAreNotFiniteAreCaughtBySim) {
    EXPECT_EQ(error_of("[initial]\nkind = \"ring\"\nn = 4\nq0 = 1e308\nradius = 1e308\n"
                       "radius_v = 1\n"),
              "x.toml:1:1: initial: spring 0: position q = inf must be finite");
}

TEST(SceneErrors, MessagesNameTheSource) {
    EXPECT_EQ(error_of("[sim]\nevery = 0\n", {}, "scenes/orbit.toml"),
              "scenes/orbit.toml:2:9: sim.every: must be >= 1, got 0");
    EXPECT_EQ(error_of("[sim]\nevery = 0\n", {}, ""),
              "<string>:2:9: sim.every: must be >= 1, got 0");
    EXPECT_THAT(file_error_of("no/such/file.toml", exit_code::unreadable),
                HasSubstr("no/such/file.toml: cannot read the scene file (No such file"));
    EXPECT_THAT(file_error_of("bad/scenes", exit_code::unreadable),
                HasSubstr("bad/scenes: cannot read the scene file (it is a folder)"));
}

TEST(SceneErrors, ControlCharactersInKeysAndOverridesStayOnOneLine) {
    EXPECT_EQ(error_of("[sim]\n\"a\\nb\" = 1\n"),
              "x.toml:2:1: sim.a\\x0ab: unknown key (allowed in [sim]: schemes, dt, steps, "
              "duration, every, threads, memory_budget, work_budget, output_budget, "
              "newton_tolerance, newton_iterations)");
    EXPECT_EQ(error_of("", {"figure.width=a\nb"}),
              "--set figure.width=a\\x0ab: figure.width: expected an integer, got a string");
}

// The sample files in tests/data/bad/scenes.

TEST(SceneBadFiles, AnEmptyOrCommentOnlyFileIsRefusedButEmptyTextParses) {
    for (const char* name : {"empty.toml", "comments_only.toml"}) {
        const std::string path = test::data_path(std::string("bad/scenes/") + name).string();
        EXPECT_EQ(file_error_of(std::string("bad/scenes/") + name),
                  path +
                      ": the scene file is empty (no tables or keys; see "
                      "assets/docs/scene-format.md)");
    }
    // the defaults stay reachable: from text, and from a file holding just a table header
    EXPECT_EQ(error_of(""), "");
    EXPECT_EQ(error_of("[sim]\n"), "");
}

TEST(SceneBadFiles, MalformedToml) {
    const std::string path = test::data_path("bad/scenes/malformed.toml").string();
    EXPECT_EQ(file_error_of("bad/scenes/malformed.toml"),
              path +
                  ":2:18: Error while parsing string: unescaped control characters other than "
                  "TAB (U+0009) are explicitly prohibited");
}

TEST(SceneBadFiles, WrongType) {
    const std::string path = test::data_path("bad/scenes/wrong_type.toml").string();
    EXPECT_EQ(file_error_of("bad/scenes/wrong_type.toml"),
              path + ":2:9: figure.width: expected an integer, got a string");
}

TEST(SceneBadFiles, UnknownKey) {
    const std::string path = test::data_path("bad/scenes/unknown_key.toml").string();
    EXPECT_EQ(file_error_of("bad/scenes/unknown_key.toml"),
              path +
                  ":3:1: sim.step: unknown key (allowed in [sim]: schemes, dt, steps, "
                  "duration, every, threads, memory_budget, work_budget, output_budget, "
                  "newton_tolerance, newton_iterations)");
}

TEST(SceneBadFiles, BinaryGarbageIsASyntaxErrorOnOneLine) {
    const std::string path = test::data_path("bad/scenes/binary.toml").string();
    const std::string message = file_error_of("bad/scenes/binary.toml");
    EXPECT_EQ(message, path + ":1:1: Encountered invalid utf-8 sequence");
    for (const char ch : message) EXPECT_GE(static_cast<unsigned char>(ch), 0x20);
}

TEST(SceneErrors, MoreThan1e12SpringStepsAreRefusedAtStepsOrDuration) {
    // five schemes x one spring x 2e11 steps is exactly the limit
    EXPECT_EQ(error_of("[sim]\nsteps = 200000000000\nevery = 200000000000\n"), "");
    EXPECT_EQ(error_of("[sim]\nsteps = 200000000001\nevery = 200000000000\n"),
              "x.toml:2:9: sim.steps: the scene takes 1000000000005 spring-steps (runs "
              "1000000000005), over the work budget of 1e+12; use fewer steps, springs, schemes "
              "or dt values, a larger convergence_dt, or raise the budget (--budget work=N or "
              "sim.work_budget)");
    EXPECT_EQ(error_of("[sim]\nschemes = [\"rk4\"]\ndt = 1e-6\nduration = 2e6\n"
                       "every = 1000000000000\n"),
              "x.toml:4:12: sim.duration: the scene takes 2e+12 spring-steps (runs 2e+12), over "
              "the work budget of 1e+12; use fewer steps, springs, schemes or dt values, a larger "
              "convergence_dt, or raise the budget (--budget work=N or sim.work_budget)");
}

TEST(SceneErrors, LongKeysAreCutInMessages) {
    const std::string key(200, 'k');
    EXPECT_EQ(error_of("[sim]\n" + key + " = 1\n"),
              "x.toml:2:1: sim." + std::string(48, 'k') +
                  "... (200 characters): unknown key (allowed in [sim]: schemes, dt, steps, "
                  "duration, every, threads, memory_budget, work_budget, output_budget, "
                  "newton_tolerance, newton_iterations)");
    EXPECT_EQ(error_of(key + " = 1\n"),
              "x.toml:1:1: " + std::string(48, 'k') +
                  "... (200 characters): unknown key (allowed at the top level: [figure], "
                  "[model], [initial], [sim], [[panel]], [animation])");
}

TEST(SceneErrors, AnimationValuesAreCheckedWhereTheyAre) {
    EXPECT_EQ(error_of("[animation]\nfps = 0\n"),
              "x.toml:2:7: animation.fps: must be between 1 and 240 frames/s, got 0");
    EXPECT_EQ(error_of("[animation]\nfps = 300\n"),
              "x.toml:2:7: animation.fps: must be between 1 and 240 frames/s, got 300");
    EXPECT_EQ(error_of("[animation]\nduration = 2\nframes = 60\n"),
              "x.toml:1:1: animation: duration and frames contradict each other; give one of "
              "them");
    EXPECT_EQ(error_of("[animation]\nframes = 0\n"),
              "x.toml:2:10: animation.frames: must be between 1 and 1000000, got 0");
    EXPECT_EQ(error_of("[animation]\nframes = 2.5\n"),
              "x.toml:2:10: animation.frames: expected an integer, got a floating-point number");
    EXPECT_EQ(error_of("[animation]\ntime_scale = -1\n"),
              "x.toml:2:14: animation.time_scale: must be > 0, got -1");
    EXPECT_EQ(error_of("[animation]\ntrail = 0\n"),
              "x.toml:2:9: animation.trail: must be > 0, got 0");
    EXPECT_EQ(error_of("[animation]\nmarkers = 1\n"),
              "x.toml:2:11: animation.markers: expected a boolean (true or false), got an integer");
    EXPECT_EQ(error_of("[animation]\nloop = 1\n"),
              "x.toml:2:1: animation.loop: unknown key (allowed in [animation]: fps, duration, "
              "frames, time_scale, trail, markers, label)");
    EXPECT_EQ(error_of("animation = 3\n"),
              "x.toml:1:13: animation: expected a table, got an integer");
    EXPECT_EQ(error_of("", {"animation.fps=1000"}),
              "--set animation.fps=1000: animation.fps: must be between 1 and 240 frames/s, got "
              "1000");
}

TEST(SceneErrors, OmegaDtBelongsToTheSweepingKindsAndIsARange) {
    EXPECT_EQ(error_of("[[panel]]\nkind = \"phase\"\nomega_dt = [0, 2]\n"),
              "x.toml:3:12: panel[0].omega_dt: only used with kind = \"spectral-radius\", "
              "\"period-error\" or \"eigenvalues\", not with kind = \"phase\"");
    EXPECT_THAT(error_of("[[panel]]\nkind = \"eigenvalues\"\nomega_dt = [-1, 2]\n"),
                HasSubstr("panel[0].omega_dt: expected [from, to] with 0 <= from < to <= 100"));
}

TEST(SceneSweeps, DefaultsAndTheRoundTrip) {
    const scene::Scene s = scene::parse_scene(
        "[[panel]]\nkind = \"eigenvalues\"\nschemes = [\"rk4\"]\n"
        "[[panel]]\nkind = \"spectral-radius\"\n"
        "[[panel]]\nkind = \"period-error\"\nomega_dt = [0.5, 2]\n",
        "x.toml");
    ASSERT_EQ(s.panels.size(), 3u);
    EXPECT_EQ(s.panels[0].kind, scene::PanelKind::eigenvalues);
    EXPECT_EQ(s.panels[0].omega_dt, (std::array<double, 2>{0, 2.5}));
    EXPECT_EQ(s.panels[0].schemes, std::vector<std::string>{"rk4"});  // any registry scheme
    EXPECT_EQ(s.panels[1].omega_dt, (std::array<double, 2>{0, 3}));
    EXPECT_EQ(s.panels[2].kind, scene::PanelKind::period_error);
    EXPECT_EQ(s.panels[2].omega_dt, (std::array<double, 2>{0.5, 2}));
    EXPECT_EQ(scene::parse_scene(scene::to_toml(s), "y.toml"), [&] {
        scene::Scene t = s;
        t.source = "y.toml";
        return t;
    }());
}

}  // namespace
}  // namespace phasespace

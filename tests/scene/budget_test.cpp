// The cost model at parse time: the requests that ran for minutes or took gigabytes are
// refused by the scene parser, one line with file:line:column, before anything runs; the
// budgets are scene keys (and --budget, tested in tests/app/budget_test.cpp).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "scene/cost.h"
#include "scene_test_util.h"

namespace phasespace {
namespace {

using test::error_of;
using ::testing::HasSubstr;
using ::testing::StartsWith;

TEST(Budgets, AConvergencePanelWithATinyDtIsOverTheWorkBudget) {
    // 8 points from 0.1 down to 1e-12 over T = 1 s: the last alone is 1e12 steps, x 5 schemes
    const std::string e =
        error_of("[[panel]]\nkind = \"convergence\"\nconvergence_dt = [1e-12, 0.1]\n");
    // the sweep: sum over i of round(1 / (0.1 x 1e-11^(i/7))) steps, 5 schemes, one spring
    double sweep = 0;
    for (int i = 0; i < 8; ++i) sweep += std::round(1 / (0.1 * std::pow(1e-11, i / 7.0)));
    EXPECT_NEAR(sweep * 5, 5137832414140, 1);
    EXPECT_EQ(e,
              "x.toml:3:18: panel[0].convergence_dt: the scene takes 5137832419140 spring-steps "
              "(runs 5000, "
              "convergence panels 5137832414140), over the work budget of 1e+12; use fewer "
              "steps, springs, schemes or dt values, a larger convergence_dt, or raise the "
              "budget (--budget work=N or sim.work_budget)");
    // raised, it is accepted
    EXPECT_EQ(error_of("[sim]\nwork_budget = 1e13\n[[panel]]\nkind = \"convergence\"\n"
                       "convergence_dt = [1e-12, 0.1]\n"),
              "");
}

TEST(Budgets, AHundredThousandDtValuesAreOverTheMemoryBudget) {
    std::string dts = "[sim]\nsteps = 1\ndt = [1e-6";
    for (int i = 2; i <= 100000; ++i) dts += ", " + std::to_string(i) + "e-6";
    dts += "]\n[figure]\nwidth = 160\nheight = 120\n";
    const std::string e = error_of(dts);
    EXPECT_THAT(e, StartsWith("x.toml:1:1: sim: the scene needs about "));
    EXPECT_THAT(e, HasSubstr("1000000 points drawn in 5 panels, 19200 px), over the memory budget "
                             "of 2 GiB;"));
    EXPECT_THAT(e, HasSubstr("(--budget memory=SIZE or sim.memory_budget)"));
}

TEST(Budgets, AFigureOverThePngEncodersLimitIsRefusedWhereItIsGiven) {
    EXPECT_EQ(error_of("[figure]\nwidth = 16384\nheight = 16384\n"),
              "x.toml:2:9: figure.width: an image of 16384 x 16384 px is over the PNG encoder's "
              "limit of 1 GiB of pixels (4 bytes each); use a smaller width, height or scale");
    EXPECT_EQ(error_of("[figure]\nwidth = 8192\nheight = 8192\nscale = 2\n"),
              "x.toml:4:9: figure.scale: an image of 16384 x 16384 px is over the PNG encoder's "
              "limit of 1 GiB of pixels (4 bytes each); use a smaller width, height or scale");
    // within the encoder's limit, refused by the memory budget only
    EXPECT_THAT(error_of("[figure]\nwidth = 16384\nheight = 16383\n"),
                HasSubstr("over the memory budget of 2 GiB"));
    EXPECT_EQ(error_of("[figure]\nwidth = 16384\nheight = 16383\n[sim]\nmemory_budget = \"16G\"\n"),
              "");
}

TEST(Budgets, ATenMegabyteTitleIsRefusedWhereItIsGiven) {
    const std::string title(10 << 20, 'x');
    EXPECT_EQ(error_of("[figure]\ntitle = \"" + title + "\"\n"),
              "x.toml:2:9: figure.title: a string of 10485760 bytes, over the limit of 4096");
    EXPECT_EQ(error_of("[figure]\ntitle = \"" + std::string(4096, 'x') + "\"\n"), "");
}

TEST(Budgets, TheOutputBudgetBoundsWhatIsWritten) {
    // a 4000 x 4000 PNG may take 61 MiB (raw rows and stored deflate): over 16 MiB
    EXPECT_EQ(error_of("[figure]\nwidth = 4000\nheight = 4000\n[sim]\noutput_budget = \"16M\"\n"),
              "x.toml:4:1: sim: the output may take up to 61.1 MiB (1 frame of 16000000 px), "
              "over the output budget of 16 MiB; use fewer frames or a smaller figure, or raise "
              "the budget (--budget output=SIZE or sim.output_budget)");
}

TEST(Budgets, TheBudgetFlagIsASceneOverride) {
    EXPECT_EQ(scene::budget_override("work=1e9"), "sim.work_budget=1e9");
    EXPECT_EQ(scene::budget_override("memory=512M"), "sim.memory_budget=\"512M\"");
    EXPECT_EQ(scene::budget_override("output=1G"), "sim.output_budget=\"1G\"");
    const auto error = [](const std::string& v) {
        try {
            (void)scene::budget_override(v);
        } catch (const InvalidInput& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_EQ(error("time=3"),
              "--budget time=3: unknown budget time (known: work, memory, output)");
    EXPECT_EQ(error("work="), "--budget work=: expected KEY=VALUE with KEY work, memory or output");
    EXPECT_EQ(error("work=nan"),
              "--budget work=nan: expected a positive number of spring-steps, such as 1e12");
    EXPECT_EQ(error("memory=lots"),
              "--budget memory=lots: expected a positive size such as \"512M\" or \"2G\"");
}

TEST(Budgets, TheAnimationFramesAreCountedAsAnimatePlansThem) {
    // 10 s run (1000 steps of 0.01) at 30 fps, time_scale 1: frames at 0, 1/30, ..., 10 s
    const scene::Scene s =
        scene::parse_scene("[animation]\nfps = 30\n[[panel]]\nkind = \"energy\"\n", "x.toml");
    EXPECT_EQ(scene::animation_frames(s), 301);
    const scene::Cost gif = scene::estimate_cost(s, scene::Request::gif);
    EXPECT_EQ(gif.frames, 301);
    EXPECT_EQ(gif.pixels, 1920.0 * 1080);
    EXPECT_EQ(gif.output_bytes, 301 * (1920.0 * 1080 * 1.5 + 2048) + 2048);
    EXPECT_EQ(gif.energy_steps, 5 * 1000);  // spring 0 of each of the 5 runs, once more
    EXPECT_EQ(scene::estimate_cost(s, scene::Request::still).energy_steps, 0);
}

}  // namespace
}  // namespace phasespace

// The cost model against the real work: for random valid scenes the spring-steps a still
// render takes (simulate_scene and build_scene_figure, as render runs them; counted by
// sim::spring_steps_taken()) lie within scene::kWorkFactor of the estimate, either way.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <random>
#include <sstream>
#include <string>

#include "figure/runs.h"
#include "figure/scene_figure.h"
#include "scene/cost.h"
#include "scene/scene.h"
#include "sim/run.h"

namespace phasespace {
namespace {

/// A random valid scene: 1-3 schemes, 1-3 dt values, a ring/line/single ensemble, steps or a
/// duration, every, and 0-2 extra panels (phase or convergence, some repeated).
std::string random_scene(std::mt19937& rng) {
    const auto pick = [&](int lo, int hi) { return std::uniform_int_distribution(lo, hi)(rng); };
    const char* schemes[] = {"forward-euler", "heun", "rk4", "backward-euler", "symplectic-euler"};
    std::ostringstream t;
    t << "[figure]\nwidth = 160\nheight = 120\n";
    t << "[initial]\n";
    switch (pick(0, 2)) {
        case 0:
            t << "kind = \"single\"\n";
            break;
        case 1:
            t << "kind = \"ring\"\nn = " << pick(2, 300) << "\n";
            break;
        default:
            t << "kind = \"line\"\nn = " << pick(2, 100) << "\n";
    }
    // lists of distinct values (a value listed twice is an error)
    const int k0 = pick(1, 50);
    t << "[model]\nk = [" << k0;
    if (pick(0, 1)) t << ", " << k0 + pick(1, 50);
    t << "]\n[sim]\nschemes = [";
    std::shuffle(std::begin(schemes), std::end(schemes), rng);
    const int ns = pick(1, 3);
    for (int i = 0; i < ns; ++i) t << (i ? ", " : "") << '"' << schemes[i] << '"';
    t << "]\ndt = [";
    const int nd = pick(1, 3), dt0 = pick(1, 100);
    for (int i = 0; i < nd; ++i) t << (i ? ", " : "") << 0.001 * (dt0 + 100 * i);
    t << "]\n";
    if (pick(0, 1)) {
        t << "steps = " << pick(0, 3000) << "\n";
    } else {
        t << "duration = " << 0.1 * pick(1, 50) << "\n";
    }
    t << "every = " << pick(1, 20) << "\n";
    const int panels = pick(0, 2);
    for (int i = 0; i < panels; ++i) {
        if (pick(0, 1)) {
            t << "[[panel]]\nkind = \"convergence\"\nconvergence_duration = " << 0.5 * pick(1, 4)
              << "\nconvergence_dt = [" << 0.0001 * pick(1, 10) << ", " << 0.01 * pick(2, 20)
              << "]\nconvergence_points = " << pick(2, 10) << "\n";
            if (pick(0, 1)) t << "repeat = \"scheme\"\n";
        } else {
            t << "[[panel]]\nkind = \"phase\"\n";
            if (pick(0, 1)) t << "repeat = \"dt\"\n";
        }
    }
    return t.str();
}

TEST(CostModel, TheEstimateBoundsTheSpringStepsARenderTakesWithinTheStatedFactor) {
    std::mt19937 rng(20261216);
    for (int trial = 0; trial < 60; ++trial) {
        const std::string text = random_scene(rng);
        const scene::Scene s = scene::parse_scene(text, "random.toml");
        const scene::Cost cost = scene::estimate_cost(s, scene::Request::still);
        const std::uint64_t before = sim::spring_steps_taken();
        const std::vector<sim::BatchRun> runs = figure::simulate_scene(s);
        (void)figure::build_scene_figure(s, runs);
        const double counted = static_cast<double>(sim::spring_steps_taken() - before);
        const double estimate = cost.spring_steps();
        EXPECT_EQ(cost.energy_steps, 0) << text;
        if (estimate == 0) {
            EXPECT_EQ(counted, 0) << text;
            continue;
        }
        EXPECT_LE(counted, estimate * scene::kWorkFactor) << text;
        EXPECT_GE(counted, estimate / scene::kWorkFactor) << text;
        // the runs alone: springs x steps, exactly, plus only the replays of overflows
        EXPECT_GE(counted, cost.run_steps) << text;
    }
}

TEST(CostModel, TheRunsOfASceneAreCountedExactlyWithoutOverflow) {
    // 7 springs x 123 steps x 2 schemes x 2 dt, no convergence panel: exactly the estimate
    const scene::Scene s = scene::parse_scene(
        "[initial]\nkind = \"line\"\nn = 7\n[sim]\nschemes = [\"rk4\", \"heun\"]\n"
        "dt = [0.01, 0.02]\nsteps = 123\n",
        "x.toml");
    const scene::Cost cost = scene::estimate_cost(s, scene::Request::still);
    EXPECT_EQ(cost.run_steps, 7.0 * 123 * 2 * 2);
    EXPECT_EQ(cost.convergence_steps, 0);
    const std::uint64_t before = sim::spring_steps_taken();
    (void)figure::simulate_scene(s);
    EXPECT_EQ(sim::spring_steps_taken() - before, 7u * 123 * 2 * 2);
}

}  // namespace
}  // namespace phasespace

// Budgets hold: the peak memory of `phasespace render` under a scene near its memory budget
// (set low with --budget so that the test takes a second) stays under the budget plus the
// process's base (the peak of a minimal render: GL context, llvmpipe, fonts), and the issue's
// quoted requests (100 000 dt values, a 16384 x 16384 figure, a 10 MB title) are refused at
// parse time without taking memory. Peak RSS from wait4()'s rusage of the child.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "fault_util.h"
#include "scene/cost.h"
#include "scene/scene.h"

namespace phasespace {
namespace {

using ::testing::HasSubstr;

struct Measured {
    test::Outcome outcome;
    double peak_bytes = 0;
};

/// Runs `phasespace args` in `dir` to its end and measures its peak RSS.
Measured run_measured(const std::vector<std::string>& args, const std::filesystem::path& dir) {
    const test::Child c = test::spawn_phasespace(args, dir, dir / "logs");
    Measured m;
    int status = 0;
    rusage ru{};
    while (::wait4(c.pid, &status, 0, &ru) < 0 && errno == EINTR) {
    }
    m.outcome.signalled = WIFSIGNALED(status);
    m.outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    m.outcome.err = test::read_text(c.err);
    m.peak_bytes = static_cast<double>(ru.ru_maxrss) * 1024;
    return m;
}

constexpr double kMiB = 1 << 20;

/// The scene text of a ring of `n` springs, one scheme, `steps` steps recorded at every step,
/// drawn as a stability panel: the memory is the trajectory's (recorded, not drawn), and the
/// render takes a fraction of a second.
std::string ring_scene(int n, std::int64_t steps) {
    return "[figure]\nwidth = 320\nheight = 240\n[initial]\nkind = \"ring\"\nn = " +
           std::to_string(n) +
           "\n[sim]\nschemes = [\"rk4\"]\ndt = 0.01\nsteps = " + std::to_string(steps) +
           "\n[[panel]]\nkind = \"stability\"\n";
}

double base_peak(const std::filesystem::path& dir) {
    std::ofstream(dir / "tiny.toml") << "[figure]\nwidth = 160\nheight = 120\n[sim]\nsteps = 1\n";
    const Measured m = run_measured({"render", "tiny.toml", "-o", "tiny.png"}, dir);
    EXPECT_EQ(m.outcome.exit_code, 0) << m.outcome.err;
    return m.peak_bytes;
}

TEST(BudgetRss, ARenderNearItsMemoryBudgetPeaksUnderTheBudgetPlusTheBase) {
    const auto dir = test::scratch_dir("budget-rss-near");
    const double base = base_peak(dir);
    const double budget = 256 * kMiB;
    // the most steps whose estimate stays within 90 % of the budget
    std::int64_t lo = 1, hi = 1 << 16;
    while (hi - lo > 1) {
        const std::int64_t mid = (lo + hi) / 2;
        scene::Scene s =
            scene::parse_scene(ring_scene(1000, mid), "x.toml", {"sim.memory_budget=\"1T\""});
        const double est = scene::estimate_cost(s, scene::Request::still).memory_bytes;
        (est <= 0.9 * budget ? lo : hi) = mid;
    }
    const double estimate = scene::estimate_cost(scene::parse_scene(ring_scene(1000, lo), "x.toml",
                                                                    {"sim.memory_budget=\"1T\""}),
                                                 scene::Request::still)
                                .memory_bytes;
    std::ofstream(dir / "near.toml") << ring_scene(1000, lo);
    const Measured m =
        run_measured({"render", "near.toml", "-o", "near.png", "--budget", "memory=256M"}, dir);
    ASSERT_EQ(m.outcome.exit_code, 0) << m.outcome.err;
    std::printf(
        "steps %lld: estimate %.0f MiB, peak RSS %.0f MiB, base %.0f MiB, budget %.0f MiB\n",
        static_cast<long long>(lo), estimate / kMiB, m.peak_bytes / kMiB, base / kMiB,
        budget / kMiB);
    EXPECT_LE(m.peak_bytes, budget + base);
    // and the estimate is not a loose bound: the render really takes most of it
    EXPECT_GE(m.peak_bytes - base, 0.5 * estimate);
    // twice the steps are refused, at once and without taking the memory
    std::ofstream(dir / "over.toml") << ring_scene(1000, 2 * lo);
    const Measured over =
        run_measured({"render", "over.toml", "-o", "over.png", "--budget", "memory=256M"}, dir);
    EXPECT_EQ(over.outcome.exit_code, 2) << over.outcome.err;
    EXPECT_THAT(over.outcome.err, HasSubstr("over the memory budget of 256 MiB"));
    EXPECT_LE(over.peak_bytes, base + 64 * kMiB);
}

TEST(BudgetRss, TheIssuesQuotedRequestsAreRefusedWithoutTakingMemory) {
    const auto dir = test::scratch_dir("budget-rss-quoted");
    const double base = base_peak(dir);
    std::string dts = "[figure]\nwidth = 160\nheight = 120\n[sim]\nsteps = 1\ndt = [1e-6";
    for (int i = 2; i <= 100000; ++i) dts += ", " + std::to_string(i) + "e-6";
    std::ofstream(dir / "dts.toml") << dts << "]\n";
    std::ofstream(dir / "huge.toml") << "[figure]\nwidth = 16384\nheight = 16384\n";
    std::ofstream(dir / "title.toml")
        << "[figure]\ntitle = \"" << std::string(10 << 20, 'x') << "\"\n";
    for (const char* name : {"dts.toml", "huge.toml", "title.toml"}) {
        const Measured m = run_measured({"render", name, "-o", "x.png"}, dir);
        EXPECT_EQ(m.outcome.exit_code, 2) << name << ": " << m.outcome.err;
        EXPECT_EQ(test::line_count(m.outcome.err), 1) << m.outcome.err;
        EXPECT_THAT(m.outcome.err, HasSubstr(std::string(name) + ":")) << m.outcome.err;
        // the TOML document itself (10 MB, or 100 000 values) is the largest thing held
        EXPECT_LE(m.peak_bytes, base + 128 * kMiB) << name;
        std::printf("%s: refused with peak RSS %.0f MiB (base %.0f MiB)\n", name,
                    m.peak_bytes / kMiB, base / kMiB);
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
}

TEST(BudgetFlag, EveryCommandTakesBudgetsAndNamesThemInItsError) {
    const auto dir = test::scratch_dir("budget-flag");
    std::ofstream(dir / "s.toml") << "[figure]\nwidth = 160\nheight = 120\n[sim]\nsteps = 100\n"
                                     "[animation]\nfps = 10\nframes = 50\n";
    // 5 schemes x 1 spring x 100 steps = 500 spring-steps
    auto m = run_measured({"render", "s.toml", "-o", "s.png", "--budget", "work=499"}, dir);
    EXPECT_EQ(m.outcome.exit_code, 2);
    EXPECT_THAT(m.outcome.err,
                HasSubstr("s.toml:5:9: sim.steps: the scene takes 500 spring-steps (runs "
                          "500), over the work budget of 499;"));
    m = run_measured({"render", "s.toml", "-o", "s.png", "--budget", "work=500"}, dir);
    EXPECT_EQ(m.outcome.exit_code, 0) << m.outcome.err;
    // animate: 50 GIF frames of 19200 px, at most 1.5 bytes a pixel and 2 KiB a frame
    m = run_measured({"animate", "s.toml", "-o", "s.gif", "--budget", "output=1M"}, dir);
    EXPECT_EQ(m.outcome.exit_code, 2);
    EXPECT_THAT(m.outcome.err,
                HasSubstr("s.toml: the output may take up to 1.47 MiB (50 frames of 19200 px), "
                          "over the output budget of 1 MiB;"));
    EXPECT_FALSE(std::filesystem::exists(dir / "s.gif"));
    m = run_measured({"render", "s.toml", "--budget", "speed=3"}, dir);
    EXPECT_EQ(m.outcome.exit_code, 2);
    EXPECT_THAT(m.outcome.err,
                HasSubstr("--budget speed=3: unknown budget speed (known: work, memory, output)"));
    // simulate: 1001 rows of a CSV at most 207 bytes each
    m = run_measured({"simulate", "-o", "x.csv", "--scheme", "rk4", "--budget", "output=100K"},
                     dir);
    EXPECT_EQ(m.outcome.exit_code, 2);
    EXPECT_THAT(m.outcome.err, HasSubstr("the CSV of 1001 rows may take up to 202 KiB, over the "
                                         "output budget of 100 KiB"));
    m = run_measured(
        {"simulate", "-o", "x.csv", "--ensemble", "ring:100000000:0.1", "--budget", "memory=64M"},
        dir);
    EXPECT_EQ(m.outcome.exit_code, 2);
    EXPECT_THAT(m.outcome.err, HasSubstr("ensemble 'ring:100000000:0.1': 100000000 points, over "
                                         "the 1677721 the memory budget allows"));
    EXPECT_LE(m.peak_bytes, 64 * kMiB);  // refused before the 1.6 GB of states are built
}

}  // namespace
}  // namespace phasespace

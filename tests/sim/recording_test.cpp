// Windowed recording: every cut holds, bit for bit, the samples a run recorded at every step has
// at those steps; after release() the window holds the latest of them and sample 0.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

#include "sim/recording.h"
#include "sim/registry.h"
#include "sim/run.h"

namespace phasespace {
namespace {

/// Two springs: a plain one and a damped one.
sim::Ensemble two_springs() {
    sim::Ensemble e;
    e.add(1.0, 0.0, 1.0, 10.0, 0.0);
    e.add(-0.5, 2.0, 0.5, 30.0, 0.1);
    return e;
}

bool same_bits(const double* a, const double* b, std::size_t n) {
    return std::memcmp(a, b, n * sizeof(double)) == 0;
}

/// Two runs over 10 s recording every 3rd step, each also recorded at every step as the
/// reference the windowed recording must match.
struct Runs {
    std::vector<sim::RunSpec> specs = {{sim::find_scheme("forward-euler"), 0.05},
                                       {sim::find_scheme("symplectic-euler"), 0.02}};
    sim::Ensemble initial = two_springs();
    std::vector<sim::RunParams> params;
    std::vector<sim::Trajectory> every_step;
    std::vector<sim::RunResult> every_step_result;

    Runs() : Runs(10) {}
    /// The runs of `run_specs` from `start` over `duration` [s].
    Runs(std::vector<sim::RunSpec> run_specs, sim::Ensemble start, double duration)
        : specs(std::move(run_specs)), initial(std::move(start)) {
        init(duration);
    }
    explicit Runs(double duration) { init(duration); }

    void init(double duration) {
        for (const sim::RunSpec& spec : specs) {
            sim::RunParams p;
            p.dt = spec.dt;
            p.steps = std::llround(duration / spec.dt);
            p.every = 3;
            params.push_back(p);
            p.every = 1;
            sim::Ensemble e = initial;
            every_step.emplace_back();
            every_step_result.push_back(sim::run(*spec.scheme, e, p, &every_step.back()));
        }
    }
};

/// Checks run `r` of a recording cut at time t against the run recorded at every step: its rows
/// (sample 0, then samples first_kept.. when a window is held), last step, final state,
/// non-finite steps and the largest |q| of the samples it no longer holds.
void expect_cut_of_full(const Runs& runs, std::size_t r, const sim::BatchRun& b, double t) {
    const sim::Trajectory& full = runs.every_step[r];
    const std::int64_t steps =
        std::min<std::int64_t>(std::llround(t / runs.specs[r].dt), runs.params[r].steps);
    const std::vector<std::int64_t> at = sim::Trajectory::sample_steps(steps, 3);
    const std::size_t n = runs.initial.size(), first = b.first_kept;
    const sim::Trajectory& x = b.trajectory;
    ASSERT_EQ(first == 0 ? x.samples() : first + x.samples() - 1, at.size()) << "t = " << t;
    for (std::size_t row = 0; row < x.samples(); ++row) {
        const std::size_t smp = first == 0 || row == 0 ? row : first + row - 1;
        const auto step = static_cast<std::size_t>(at[smp]);
        if (first == 0) {
            EXPECT_EQ(x.step(row), at[smp]);
        }
        ASSERT_TRUE(same_bits(x.q_row(row), full.q_row(step), n)) << "t = " << t << " row " << row;
        ASSERT_TRUE(same_bits(x.v_row(row), full.v_row(step), n)) << "t = " << t << " row " << row;
    }
    if (first > 0) {
        EXPECT_EQ(b.last_step, steps);
    }
    EXPECT_TRUE(same_bits(b.final_state.q.data(), full.q_row(static_cast<std::size_t>(steps)), n));
    EXPECT_TRUE(same_bits(b.final_state.v.data(), full.v_row(static_cast<std::size_t>(steps)), n));
    for (std::size_t j = 0; j < n; ++j) {
        const std::int64_t st = runs.every_step_result[r].nonfinite_step[j];
        EXPECT_EQ(b.result.nonfinite_step[j], st <= steps ? st : -1) << "t = " << t << " " << j;
        double dropped = 0;
        for (std::size_t smp = 1; smp < first; ++smp) {
            const double q = full.q(j, static_cast<std::size_t>(at[smp]));
            if (std::isfinite(q)) dropped = std::max(dropped, std::abs(q));
        }
        EXPECT_EQ(b.dropped_max_abs_q[j], dropped) << "t = " << t << " spring " << j;
    }
}

TEST(WindowedRecording, EveryCutHoldsTheSamplesOfARunRecordedAtEveryStep) {
    const Runs runs;
    sim::WindowedRecording rec(runs.specs, runs.initial, runs.params);
    for (const double t : {0.0, 0.0, 0.04, 0.05, 0.31, 0.31, 1.0, 2.57, 9.99, 10.0, 12.0}) {
        const std::vector<sim::BatchRun>& cut = rec.until(t);
        ASSERT_EQ(cut.size(), 2u);
        for (std::size_t r = 0; r < cut.size(); ++r) {
            EXPECT_EQ(cut[r].first_kept, 0u);
            expect_cut_of_full(runs, r, cut[r], t);
        }
    }
}

TEST(WindowedRecording, AReleasedRecordingHoldsSampleZeroAndTheLatestSamplesInAtMostTwiceTheRows) {
    const Runs runs;
    sim::WindowedRecording rec(runs.specs, runs.initial, runs.params);
    const std::size_t keep = 7;  // the caller reads the last 7 samples of each run
    std::vector<bool> windowed(runs.specs.size(), false);
    for (double t = 0.13; t < 10.5; t += 0.13) {
        const std::vector<sim::BatchRun>& cut = rec.until(t);
        std::vector<std::size_t> need;
        for (std::size_t r = 0; r < cut.size(); ++r) {
            expect_cut_of_full(runs, r, cut[r], t);
            const std::size_t first = std::max<std::size_t>(cut[r].first_kept, 1);
            const std::size_t samples = first + cut[r].trajectory.samples() - 1;
            need.push_back(samples - std::min(samples, keep));
        }
        rec.release(need);
        for (std::size_t r = 0; r < cut.size(); ++r) {
            windowed[r] = windowed[r] || cut[r].first_kept > 0;
            if (cut[r].first_kept > 0) {
                EXPECT_LE(cut[r].first_kept, need[r]);
            }
            EXPECT_LE(cut[r].trajectory.samples(), 2 * keep) << "t = " << t;
            expect_cut_of_full(runs, r, cut[r], t);  // release keeps the values it holds
        }
    }
    EXPECT_EQ(windowed, std::vector<bool>(runs.specs.size(), true));
    // a row is 64 springs (one tile) of q and v
    EXPECT_LE(rec.recorded_bytes(), 2 * 2 * keep * 64 * 2 * sizeof(double));
}

TEST(WindowedRecording, ARunThatOverflowsGoesOnAsTheSingleRunDoes) {
    // the orbit: forward Euler at k = 100, dt = 0.5 grows by sqrt(1 + 25) a step and
    // overflows after about 430 steps (t = 215 s); the animation cut it at every 75 s
    sim::Ensemble spring;
    spring.add(1.0, 0.0, 1.0, 100.0, 0.0);
    spring.add(0.5, 0.0, 1.0, 1.0, 0.0);  // a spring that stays finite, in the same tile
    const Runs runs({{sim::find_scheme("forward-euler"), 0.5}}, spring, 300);
    const std::int64_t overflow = runs.every_step_result[0].nonfinite_step[0];
    ASSERT_GT(overflow, 0);
    ASSERT_LT(overflow, 600);
    EXPECT_EQ(runs.every_step_result[0].nonfinite_step[1], -1);
    sim::WindowedRecording rec(runs.specs, runs.initial, runs.params);
    for (const double t : {0.0, 75.0, 150.0, 225.0, 300.0}) {
        const std::vector<sim::BatchRun>& cut = rec.until(t);
        expect_cut_of_full(runs, 0, cut[0], t);
        EXPECT_EQ(cut[0].result.nonfinite_step[0],
                  t >= 0.5 * static_cast<double>(overflow) ? overflow : -1);
    }
}

}  // namespace
}  // namespace phasespace

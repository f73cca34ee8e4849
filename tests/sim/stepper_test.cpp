// The tile stepper: the states it steps and visits are sim::run's, bit for bit, for every
// scheme and thread count, uniform or varied springs; its visits come after every `every`-th
// step and the last, once per tile; a stop request ends a call between tiles.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <cstring>
#include <mutex>

#include "core/error.h"
#include "core/stop.h"
#include "sim/initial_conditions.h"
#include "sim/registry.h"
#include "sim/run.h"
#include "sim/stepper.h"

namespace phasespace {
namespace {

sim::Ensemble springs(std::size_t n, bool varied) {
    const auto pts = sim::random_points(n, 7, {-2, 2, -5, 5});
    sim::Ensemble e;
    for (std::size_t i = 0; i < n; ++i) {
        if (varied) {
            e.add(pts[i].q, pts[i].v, 0.5 + 0.01 * static_cast<double>(i % 17),
                  10 + static_cast<double>(i % 29), 0.05 * static_cast<double>(i % 3));
        } else {
            e.add(pts[i].q, pts[i].v, 1, 100, 0);
        }
    }
    return e;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

class TileStepperScheme : public ::testing::TestWithParam<std::string> {};

TEST_P(TileStepperScheme, StatesAndVisitsAreRunsBitForBit) {
    const sim::SchemePtr scheme = sim::find_scheme(GetParam());
    for (const bool varied : {false, true}) {
        const sim::Ensemble initial = springs(150, varied);  // two full tiles and a partial one
        sim::RunParams p;
        p.dt = 0.01, p.steps = 40, p.threads = 1;
        // the states sim::run reaches after 14 and 40 steps
        sim::Ensemble at14 = initial, at40 = initial;
        p.steps = 14;
        sim::run(*scheme, at14, p);
        p.steps = 40;
        sim::run(*scheme, at40, p);
        for (const int threads : {1, 2, 3}) {
            sim::Ensemble e = initial;
            sim::TileStepper stepper(*scheme, e, threads);
            std::vector<double> q14(150), v14(150);
            std::vector<int> visits(150, 0);
            std::mutex m;
            stepper.step(0.01, 40, 7,
                         [&](std::size_t worker, std::size_t first, const double* q,
                             const double* v, std::size_t count) {
                             ASSERT_LT(worker, stepper.workers());
                             const std::lock_guard lock(m);
                             for (std::size_t i = 0; i < count; ++i) {
                                 // visits after steps 7, 14, 21, 28, 35 and 40
                                 if (++visits[first + i] == 2)
                                     q14[first + i] = q[i], v14[first + i] = v[i];
                             }
                         });
            EXPECT_TRUE(same_bits(e.q, at40.q)) << threads << " " << varied;
            EXPECT_TRUE(same_bits(e.v, at40.v)) << threads << " " << varied;
            EXPECT_TRUE(same_bits(q14, at14.q)) << threads << " " << varied;
            EXPECT_TRUE(same_bits(v14, at14.v)) << threads << " " << varied;
            EXPECT_EQ(visits, std::vector<int>(150, 6));
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Schemes, TileStepperScheme,
                         ::testing::Values("forward-euler", "symplectic-euler", "backward-euler",
                                           "rk4", "yoshida4"));

TEST(TileStepper, VisitsAtTheStepsAskedAndFindsTheStepsSimRunFindsOverflowsAt) {
    // stiff springs under forward Euler: |state| grows ~ dt w per step and overflows between
    // steps 100 and 400, spring by spring
    sim::Ensemble initial;
    for (std::size_t i = 0; i < 150; ++i)
        initial.add(1, 0, 1, 1e4 * (1 + static_cast<double>(i % 13)), 0);
    const sim::SchemePtr scheme = sim::find_scheme("forward-euler");
    sim::RunParams p;
    p.dt = 0.1, p.steps = 400, p.threads = 1;
    sim::Ensemble at9 = initial, whole = initial;
    const sim::RunResult want = sim::run(*scheme, whole, p);
    p.steps = 9;
    sim::run(*scheme, at9, p);
    ASSERT_EQ(want.diverged(), 150u);
    for (const int threads : {1, 2}) {
        sim::Ensemble e = initial;
        sim::TileStepper stepper(*scheme, e, threads);
        std::vector<std::int64_t> nonfinite(150, -1);
        std::vector<double> q9(150);
        std::vector<int> seen(150, 0);
        std::mutex m;
        // two pieces, as a stream steps from frame to frame: 0 .. 150 (visits after 0, 9 and
        // 150) and 150 .. 400
        const std::vector<std::int64_t> at = {0, 9, 150};
        stepper.step_visiting(
            0.1, 150, at,
            [&](std::size_t, std::size_t visit, std::size_t first, const double* q, const double*,
                std::size_t count) {
                const std::lock_guard lock(m);
                for (std::size_t i = 0; i < count; ++i) {
                    ++seen[first + i];
                    if (visit == 0) {
                        EXPECT_EQ(q[i], 1.0);
                    }
                    if (visit == 1) q9[first + i] = q[i];
                }
            },
            nonfinite.data(), 0);
        stepper.step_visiting(0.1, 250, std::vector<std::int64_t>{}, {}, nonfinite.data(), 150);
        EXPECT_EQ(seen, std::vector<int>(150, 3));
        EXPECT_TRUE(same_bits(q9, at9.q)) << threads;
        EXPECT_EQ(nonfinite, want.nonfinite_step) << threads;
        for (std::size_t i = 0; i < 150; ++i) {
            EXPECT_GT(nonfinite[i], 100) << i;
            EXPECT_TRUE(std::isnan(e.q[i]) == std::isnan(whole.q[i])) << i;
        }
    }
    std::vector<std::int64_t> descending = {5, 3};
    sim::Ensemble e = initial;
    EXPECT_THROW(sim::TileStepper(*scheme, e).step_visiting(0.1, 9, descending, {}),
                 sim::InvalidRunParams);
}

TEST(TileStepper, NoStepsVisitsTheStatesOnceAndBadArgumentsAreRefused) {
    sim::Ensemble e = springs(70, false);
    const sim::Ensemble initial = e;
    sim::TileStepper stepper(*sim::find_scheme("forward-euler"), e, 2);
    std::size_t seen = 0;
    stepper.step(0.01, 0, 1,
                 [&](std::size_t, std::size_t, const double*, const double*, std::size_t count) {
                     seen += count;
                 });
    EXPECT_EQ(seen, 70u);
    EXPECT_TRUE(same_bits(e.q, initial.q));
    EXPECT_THROW(stepper.step(0, 1, 1, {}), sim::InvalidRunParams);
    EXPECT_THROW(stepper.step(0.01, 1, 0, {}), sim::InvalidRunParams);
    sim::Ensemble bad = springs(3, false);
    bad.m[1] = -1;
    EXPECT_THROW(sim::TileStepper(*sim::find_scheme("rk4"), bad), InvalidInput);
}

TEST(TileStepper, AStopRequestedWhileATileStepsStepsNoFurtherTile) {
    // five tiles on one thread; the visitor of the first asks to stop, as a SIGTERM handler
    // sets the flag: that tile is stepped and stored, the four after it are left as they were
    const std::size_t n = 5 * sim::kTileSprings;
    const sim::Ensemble initial = springs(n, false);
    const sim::SchemePtr scheme = sim::find_scheme("forward-euler");
    sim::Ensemble whole = initial;
    sim::RunParams p;
    p.dt = 0.01, p.steps = 12, p.threads = 1;
    sim::run(*scheme, whole, p);
    volatile std::sig_atomic_t flag = 0;
    sim::Ensemble e = initial;
    sim::TileStepper stepper(*scheme, e, 1, core::StopToken(&flag));
    std::vector<std::size_t> visited;
    const bool done = stepper.step(
        0.01, 12, 12,
        [&](std::size_t, std::size_t first, const double*, const double*, std::size_t) {
            visited.push_back(first);
            flag = SIGTERM;
        });
    EXPECT_FALSE(done);
    EXPECT_EQ(visited, std::vector<std::size_t>{0});
    for (std::size_t i = 0; i < n; ++i) {
        const sim::Ensemble& want = i < sim::kTileSprings ? whole : initial;
        ASSERT_EQ(std::memcmp(&e.q[i], &want.q[i], sizeof(double)), 0) << i;
        ASSERT_EQ(std::memcmp(&e.v[i], &want.v[i], sizeof(double)), 0) << i;
    }
    // requested before the call: no tile; never requested: every tile, true
    sim::Ensemble f = initial;
    EXPECT_FALSE(sim::TileStepper(*scheme, f, 2, core::StopToken(&flag)).step(0.01, 12, 1, {}));
    EXPECT_TRUE(same_bits(f.q, initial.q));
    volatile std::sig_atomic_t never = 0;
    EXPECT_TRUE(sim::TileStepper(*scheme, f, 2, core::StopToken(&never)).step(0.01, 12, 1, {}));
    EXPECT_TRUE(same_bits(f.q, whole.q));
}

}  // namespace
}  // namespace phasespace

// The stepping loop: ensembles, threads, recording, overflow and validation.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
#include <cstring>

#include "core/error.h"
#include "sim/initial_conditions.h"
#include "sim/registry.h"
#include "sim/run.h"
#include "test_util.h"

namespace phasespace {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

sim::Ensemble varied_ensemble(std::size_t n) {
    const auto pts = sim::random_points(n, 42, {-2, 2, -5, 5});
    sim::Ensemble e;
    for (std::size_t i = 0; i < n; ++i) {
        e.add(pts[i].q, pts[i].v, 0.5 + 0.01 * static_cast<double>(i % 17),
              10 + static_cast<double>(i % 29), 0.05 * static_cast<double>(i % 3));
    }
    return e;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

class EveryScheme : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryScheme, EnsembleEqualsSingleSpringRunsBitForBit) {
    const sim::SchemePtr scheme = sim::find_scheme(GetParam());
    const sim::Scheme& s = *scheme;
    sim::Ensemble e = varied_ensemble(150);  // two full tiles and a partial one
    const sim::Ensemble initial = e;
    sim::RunParams p;
    p.dt = 0.01;
    p.steps = 300;
    p.threads = 1;
    sim::run(s, e, p);
    for (std::size_t i = 0; i < e.size(); ++i) {
        const auto [q, v] = test::step_single(s, initial.m[i], initial.k[i], initial.c[i],
                                              initial.q[i], initial.v[i], p.dt, p.steps);
        ASSERT_EQ(std::bit_cast<std::uint64_t>(q), std::bit_cast<std::uint64_t>(e.q[i])) << i;
        ASSERT_EQ(std::bit_cast<std::uint64_t>(v), std::bit_cast<std::uint64_t>(e.v[i])) << i;
    }
}

TEST_P(EveryScheme, OneTwoAndSevenThreadsGiveIdenticalBits) {
    const sim::SchemePtr scheme = sim::find_scheme(GetParam());
    const sim::Scheme& s = *scheme;
    std::vector<sim::Ensemble> finals;
    std::vector<sim::Trajectory> trajs(3);
    const int threads[] = {1, 2, 7};
    for (int t = 0; t < 3; ++t) {
        sim::Ensemble e = varied_ensemble(1000);
        sim::RunParams p;
        p.dt = 0.02;
        p.steps = 100;
        p.every = 7;
        p.threads = threads[t];
        sim::run(s, e, p, &trajs[static_cast<std::size_t>(t)]);
        finals.push_back(std::move(e));
    }
    for (int t = 1; t < 3; ++t) {
        EXPECT_TRUE(same_bits(finals[0].q, finals[static_cast<std::size_t>(t)].q));
        EXPECT_TRUE(same_bits(finals[0].v, finals[static_cast<std::size_t>(t)].v));
        const auto& a = trajs[0];
        const auto& b = trajs[static_cast<std::size_t>(t)];
        ASSERT_EQ(a.samples(), b.samples());
        for (std::size_t r = 0; r < a.samples(); ++r) {
            ASSERT_EQ(std::memcmp(a.q_row(r), b.q_row(r), a.springs() * 8), 0) << r;
            ASSERT_EQ(std::memcmp(a.v_row(r), b.v_row(r), a.springs() * 8), 0) << r;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(AllSchemes, EveryScheme, ::testing::ValuesIn(test::builtin_scheme_names()),
                         test::scheme_param_name);

TEST(Recording, SamplesEveryNthStepAndTheLast) {
    EXPECT_EQ(sim::Trajectory::sample_steps(10, 3), (std::vector<std::int64_t>{0, 3, 6, 9, 10}));
    EXPECT_EQ(sim::Trajectory::sample_steps(9, 3), (std::vector<std::int64_t>{0, 3, 6, 9}));
    EXPECT_EQ(sim::Trajectory::sample_steps(0, 5), (std::vector<std::int64_t>{0}));

    const auto& s = *sim::find_scheme("rk4");
    sim::Ensemble e = varied_ensemble(70);
    const sim::Ensemble initial = e;
    sim::RunParams p;
    p.dt = 0.01;
    p.steps = 600;  // crosses the 256-step check interval twice
    p.every = 7;
    sim::Trajectory traj;
    sim::run(s, e, p, &traj);
    ASSERT_EQ(traj.samples(), 600u / 7 + 2);
    for (std::size_t smp : {std::size_t{0}, std::size_t{1}, std::size_t{36}, std::size_t{37},
                            traj.samples() - 2, traj.samples() - 1}) {
        for (std::size_t i : {std::size_t{0}, std::size_t{63}, std::size_t{64}, std::size_t{69}}) {
            const auto [q, v] = test::step_single(s, initial.m[i], initial.k[i], initial.c[i],
                                                  initial.q[i], initial.v[i], p.dt, traj.step(smp));
            EXPECT_EQ(traj.q(i, smp), q) << "sample " << smp << " spring " << i;
            EXPECT_EQ(traj.v(i, smp), v) << "sample " << smp << " spring " << i;
        }
    }
    EXPECT_DOUBLE_EQ(traj.t(traj.samples() - 1), 6.0);
}

TEST(Recording, ReusesItsBuffers) {
    sim::Trajectory traj;
    sim::Ensemble e = varied_ensemble(10);
    sim::RunParams p;
    p.steps = 1000;
    sim::run(*sim::find_scheme("heun"), e, p, &traj);
    const double* before = traj.q_row(0);
    p.steps = 500;
    sim::run(*sim::find_scheme("heun"), e, p, &traj);
    EXPECT_EQ(traj.q_row(0), before);
    EXPECT_EQ(traj.samples(), 501u);
}

TEST(Overflow, FlagsTheFirstNonFiniteStepAndSparesTheOthers) {
    const auto& s = *sim::find_scheme("forward-euler");
    const double dt = 0.5;
    sim::Ensemble e;
    e.add(1, 0, 1, 100, 0);     // |1 + dt^2 k/m| = 26 per step: overflows
    e.add(1, 0, 1, 0.01, 0);    // stable enough over the run
    e.add(1e-3, 0, 1, 400, 0);  // overflows later than spring 0
    const sim::Ensemble initial = e;
    sim::RunParams p;
    p.dt = dt;
    p.steps = 2000;
    const sim::RunResult r = sim::run(s, e, p);
    // Independent count: the notes' forward Euler until q or v is not finite.
    for (std::size_t i : {std::size_t{0}, std::size_t{2}}) {
        double q = initial.q[i], v = initial.v[i];
        long first = -1;
        for (long n = 1; n <= 2000 && first < 0; ++n) {
            const double v1 = v - dt * (initial.k[i] / initial.m[i]) * q;
            q = q + dt * v;
            v = v1;
            if (!std::isfinite(q) || !std::isfinite(v)) first = n;
        }
        ASSERT_GT(first, 0);
        EXPECT_EQ(r.nonfinite_step[i], first) << "spring " << i;
    }
    EXPECT_EQ(r.nonfinite_step[1], -1);
    EXPECT_EQ(r.diverged(), 2u);
    const auto [q1, v1] = test::step_single(s, 1, 0.01, 0, 1, 0, dt, 2000);
    EXPECT_EQ(e.q[1], q1);
    EXPECT_EQ(e.v[1], v1);
}

TEST(Validation, EveryBadValueIsNamed) {
    auto run_with = [](double m, double k, double c, double dt, double q = 1) {
        sim::Ensemble e;
        e.add(q, 0, m, k, c);
        sim::RunParams p;
        p.dt = dt;
        p.steps = 10;
        sim::run(*sim::find_scheme("rk4"), e, p);
    };
    const double nan = std::nan(""), inf = INFINITY;
    EXPECT_THAT(test::error_of([&] { run_with(-1, 100, 0, 0.01); }), HasSubstr("mass m = -1"));
    EXPECT_THAT(test::error_of([&] { run_with(0, 100, 0, 0.01); }), HasSubstr("mass m = 0"));
    EXPECT_THAT(test::error_of([&] { run_with(nan, 100, 0, 0.01); }), HasSubstr("mass m = nan"));
    EXPECT_THAT(test::error_of([&] { run_with(1, 0, 0, 0.01); }), HasSubstr("stiffness k = 0"));
    EXPECT_THAT(test::error_of([&] { run_with(1, inf, 0, 0.01); }), HasSubstr("stiffness k = inf"));
    EXPECT_THAT(test::error_of([&] { run_with(1, 100, -0.5, 0.01); }),
                HasSubstr("damping c = -0.5"));
    EXPECT_THAT(test::error_of([&] { run_with(1, 100, nan, 0.01); }), HasSubstr("damping c = nan"));
    EXPECT_THAT(test::error_of([&] { run_with(1, 100, 0, 0); }), HasSubstr("dt = 0"));
    EXPECT_THAT(test::error_of([&] { run_with(1, 100, 0, -0.1); }), HasSubstr("dt = -0.1"));
    EXPECT_THAT(test::error_of([&] { run_with(1, 100, 0, inf); }), HasSubstr("dt = inf"));
    EXPECT_THAT(test::error_of([&] { run_with(1, 100, 0, nan); }), HasSubstr("dt = nan"));
    EXPECT_THAT(test::error_of([&] { run_with(1, 100, 0, 0.01, nan); }),
                HasSubstr("position q = nan"));
    EXPECT_THAT(test::error_of([&] {
                    sim::Ensemble e;
                    sim::run(*sim::find_scheme("rk4"), e, {});
                }),
                HasSubstr("no springs"));
    EXPECT_THAT(test::error_of([&] {
                    sim::Ensemble e;
                    e.add(1, 0, 1, 1, 0);
                    sim::RunParams p;
                    p.steps = -3;
                    sim::run(*sim::find_scheme("rk4"), e, p);
                }),
                HasSubstr("steps = -3"));
    EXPECT_THAT(test::error_of([&] {
                    sim::Ensemble e;
                    e.add(1, 0, 1, 1, 0);
                    sim::RunParams p;
                    p.every = 0;
                    sim::run(*sim::find_scheme("rk4"), e, p);
                }),
                HasSubstr("every = 0"));
}

TEST(Validation, SpringIndexIsNamed) {
    sim::Ensemble e = varied_ensemble(5);
    e.k[3] = -2;
    EXPECT_THAT(test::error_of([&] { sim::validate(e); }), HasSubstr("spring 3: stiffness k = -2"));
}

TEST(Validation, MemoryBudgetIsCheckedBeforeAllocating) {
    sim::Ensemble e = varied_ensemble(1000);
    sim::RunParams p;
    p.steps = 1'000'000'000;
    sim::Trajectory traj;
    const std::string msg =
        test::error_of([&] { sim::run(*sim::find_scheme("rk4"), e, p, &traj); });
    EXPECT_THAT(msg, HasSubstr("1000 springs x 1000000001 samples"));
    EXPECT_THAT(msg, HasSubstr("memory budget of 2 GiB"));
    EXPECT_THAT(msg, Not(HasSubstr("--")));  // sim knows no flags: its callers name them
    EXPECT_EQ(traj.samples(), 0u);           // nothing was sized
    EXPECT_THAT(test::error_of([&] {
                    sim::make_ensemble(sim::grid_points(100000, 100000, {}), {1}, {1}, {0});
                }),
                HasSubstr("grid: too many points"));
    EXPECT_THAT(test::error_of([&] {
                    sim::make_ensemble(sim::grid_points(100, 100, {}), {1, 2}, {1, 2, 3}, {0},
                                       std::size_t{1} << 20);
                }),
                HasSubstr("60000 springs needs 2.29 MiB, over the memory budget of 1 MiB"));
}

TEST(Batch, RunsSchemesTimesDtsAndChecksTheirCombinedBudget) {
    sim::Ensemble e = varied_ensemble(3);
    std::vector<sim::RunSpec> specs;
    for (const char* n : {"forward-euler", "backward-euler"})
        for (double dt : {0.01, 0.02}) specs.push_back({sim::find_scheme(n), dt});
    sim::RunParams p;
    p.steps = 50;
    const auto runs = sim::run_batch(specs, e, p);
    ASSERT_EQ(runs.size(), 4u);
    for (const auto& r : runs) {
        const auto [q, v] = test::step_single(*r.spec.scheme, e.m[1], e.k[1], e.c[1], e.q[1],
                                              e.v[1], r.spec.dt, 50);
        EXPECT_EQ(r.final_state.q[1], q);
        EXPECT_EQ(r.trajectory.v(1, 50), v);
    }
    p.memory_budget = 3 * 64 * 51 * 16;  // rows padded to 64 springs: room for three of four
    EXPECT_THAT(test::error_of([&] { sim::run_batch(specs, e, p); }), HasSubstr("batch of 4 runs"));
}

}  // namespace
}  // namespace phasespace

// The notes' five schemes against their update equations, evaluated independently here.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>

#include "sim/registry.h"
#include "test_util.h"

namespace phasespace {
namespace {

struct State {
    double v, q;
};

// The notes' equations, written as in the lecture (Y = (v, q), f(Y) = (-k/m q, v)).
using Update = std::function<State(State, double dt, double k, double m)>;

State forward_euler(State y, double dt, double k, double m) {
    return {y.v - dt * k / m * y.q, y.q + dt * y.v};
}

State f(State y, double k, double m) { return {-k / m * y.q, y.v}; }
State add(State y, double s, State d) { return {y.v + s * d.v, y.q + s * d.q}; }

State heun(State y, double dt, double k, double m) {
    const State k1 = f(y, k, m);
    const State k2 = f(add(y, dt, k1), k, m);
    return {y.v + dt / 2 * (k1.v + k2.v), y.q + dt / 2 * (k1.q + k2.q)};
}

State rk4(State y, double dt, double k, double m) {
    const State k1 = f(y, k, m);
    const State k2 = f(add(y, dt / 2, k1), k, m);
    const State k3 = f(add(y, dt / 2, k2), k, m);
    const State k4 = f(add(y, dt, k3), k, m);
    return {y.v + dt / 6 * (k1.v + 2 * k2.v + 2 * k3.v + k4.v),
            y.q + dt / 6 * (k1.q + 2 * k2.q + 2 * k3.q + k4.q)};
}

State backward_euler(State y, double dt, double k, double m) {
    const double v1 = (y.v - dt * k / m * y.q) / (1 + dt * dt * k / m);
    return {v1, y.q + dt * v1};
}

State symplectic_euler(State y, double dt, double k, double m) {
    const double v1 = y.v - dt * k / m * y.q;
    return {v1, y.q + dt * v1};
}

struct Case {
    const char* name;
    Update update;
};

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
    return test::test_name(info.param.name);
}

class NotesScheme : public ::testing::TestWithParam<Case> {};

TEST_P(NotesScheme, OneStepEqualsTheNotesUpdateFromSeveralStates) {
    const sim::SchemePtr scheme = sim::find_scheme(GetParam().name);
    const State states[] = {{0, 1}, {1, 0}, {-3.5, 0.25}, {2.0, -1.75}, {1e-3, 1e3}};
    const double params[][3] = {{0.01, 100, 1}, {0.1, 4, 2}, {0.05, 1, 0.5}, {0.3, 30, 3}};
    for (const State y : states) {
        for (const auto& [dt, k, m] : params) {
            const State want = GetParam().update(y, dt, k, m);
            const auto [q, v] = test::step_single(*scheme, m, k, 0, y.q, y.v, dt, 1);
            EXPECT_TRUE(test::within_ulps(q, want.q, 4, std::abs(y.q) + std::abs(y.v)))
                << "q " << q << " vs " << want.q << " dt=" << dt << " k=" << k << " m=" << m;
            EXPECT_TRUE(test::within_ulps(v, want.v, 4, std::abs(y.q) + std::abs(y.v)))
                << "v " << v << " vs " << want.v << " dt=" << dt << " k=" << k << " m=" << m;
        }
    }
}

TEST_P(NotesScheme, ThousandStepsAgreeWithTheNotesUpdate) {
    const sim::SchemePtr scheme = sim::find_scheme(GetParam().name);
    const double dt = 0.01, k = 100, m = 1;
    State y{0, 1};
    for (int i = 0; i < 1000; ++i) y = GetParam().update(y, dt, k, m);
    const auto [q, v] = test::step_single(*scheme, m, k, 0, 1, 0, dt, 1000);
    const double amplitude = std::hypot(y.q, y.v / 10);
    EXPECT_NEAR(q, y.q, 1e-12 * amplitude);
    EXPECT_NEAR(v, y.v, 1e-12 * amplitude * 10);
    // and the run really moved the spring: after 1000 steps (t = 10 s) the state is not the start
    EXPECT_GT(std::abs(q - 1) + std::abs(v), 0.1);
}

INSTANTIATE_TEST_SUITE_P(Lecture, NotesScheme,
                         ::testing::Values(Case{"forward-euler", forward_euler}, Case{"heun", heun},
                                           Case{"rk4", rk4}, Case{"backward-euler", backward_euler},
                                           Case{"symplectic-euler", symplectic_euler}),
                         case_name);

TEST(NotesSchemes, LectureListIsTheNotesFiveInOrder) {
    const auto five = sim::lecture_schemes();
    ASSERT_EQ(five.size(), 5u);
    EXPECT_EQ(five[0]->info().name, "forward-euler");
    EXPECT_EQ(five[1]->info().name, "heun");
    EXPECT_EQ(five[2]->info().name, "rk4");
    EXPECT_EQ(five[3]->info().name, "backward-euler");
    EXPECT_EQ(five[4]->info().name, "symplectic-euler");
}

TEST(DampedSchemes, ForwardBackwardAndSymplecticEulerFollowTheirDampedUpdates) {
    const double m = 2, k = 50, c = 3, dt = 0.02, q0 = 0.7, v0 = -1.3;
    const double a = -(k * q0 + c * v0) / m;
    {
        const auto [q, v] =
            test::step_single(*sim::find_scheme("forward-euler"), m, k, c, q0, v0, dt, 1);
        EXPECT_NEAR(v, v0 + dt * a, 1e-15);
        EXPECT_NEAR(q, q0 + dt * v0, 1e-15);
    }
    {
        const auto [q, v] =
            test::step_single(*sim::find_scheme("symplectic-euler"), m, k, c, q0, v0, dt, 1);
        EXPECT_NEAR(v, v0 + dt * a, 1e-15);
        EXPECT_NEAR(q, q0 + dt * (v0 + dt * a), 1e-15);
    }
    {
        // backward Euler: v1 = v0 + dt (-(k q1 + c v1) / m), q1 = q0 + dt v1
        const auto [q, v] =
            test::step_single(*sim::find_scheme("backward-euler"), m, k, c, q0, v0, dt, 1);
        EXPECT_NEAR(v, v0 + dt * (-(k * q + c * v) / m), 1e-14);
        EXPECT_NEAR(q, q0 + dt * v, 1e-15);
    }
    {
        // implicit midpoint: Y1 = Y0 + dt f((Y0 + Y1) / 2)
        const auto [q, v] =
            test::step_single(*sim::find_scheme("implicit-midpoint"), m, k, c, q0, v0, dt, 1);
        const double qm = 0.5 * (q0 + q), vm = 0.5 * (v0 + v);
        EXPECT_NEAR(v, v0 + dt * (-(k * qm + c * vm) / m), 1e-14);
        EXPECT_NEAR(q, q0 + dt * vm, 1e-15);
    }
}

}  // namespace
}  // namespace phasespace

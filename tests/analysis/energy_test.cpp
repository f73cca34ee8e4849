// Energy behaviour the lecture states for the Euler family.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "analysis/energy.h"
#include "analysis/step_matrix.h"
#include "sim/registry.h"
#include "sim/run.h"

namespace phasespace {
namespace {

struct Params {
    double m, k, dt;
};
const Params kParams[] = {{1, 100, 0.01}, {2, 3, 0.1}, {0.5, 40, 0.03}};

/// Energies after each of `steps` steps of one spring from (1, 0.3), recorded every step.
std::vector<double> energies(const char* scheme, const Params& p, long steps) {
    sim::Ensemble e;
    e.add(1, 0.3, p.m, p.k, 0);
    sim::RunParams rp;
    rp.dt = p.dt;
    rp.steps = steps;
    sim::Trajectory traj;
    sim::run(*sim::find_scheme(scheme), e, rp, &traj);
    std::vector<double> out;
    for (std::size_t s = 0; s < traj.samples(); ++s) {
        out.push_back(analysis::energy(p.m, p.k, traj.q(0, s), traj.v(0, s)));
    }
    return out;
}

TEST(Energy, ForwardEulerMultipliesByOnePlusDtSquaredKOverMPerStep) {
    for (const Params& p : kParams) {
        const double factor = 1 + p.dt * p.dt * p.k / p.m;
        const std::vector<double> e = energies("forward-euler", p, 200);
        for (std::size_t i = 1; i < e.size(); ++i) EXPECT_NEAR(e[i] / e[i - 1], factor, 1e-13);
        EXPECT_NEAR(e.back() / e.front(), std::pow(factor, 200), 1e-11 * std::pow(factor, 200));
    }
}

TEST(Energy, BackwardEulerDividesByOnePlusDtSquaredKOverMPerStep) {
    for (const Params& p : kParams) {
        const double factor = 1 / (1 + p.dt * p.dt * p.k / p.m);
        const std::vector<double> e = energies("backward-euler", p, 200);
        for (std::size_t i = 1; i < e.size(); ++i) EXPECT_NEAR(e[i] / e[i - 1], factor, 1e-13);
    }
}

TEST(Energy, SymplecticEulerHasUnitDeterminant) {
    for (const Params& p : kParams) {
        for (const char* name : {"symplectic-euler", "symplectic-euler-q", "velocity-verlet",
                                 "implicit-midpoint", "yoshida4"}) {
            const auto a = analysis::analyse_step(*sim::find_scheme(name), p.dt, p.m, p.k, 0);
            EXPECT_NEAR(a.determinant, 1.0, 4e-16) << name;
            EXPECT_EQ(a.verdict, analysis::Verdict::closed) << name;
        }
    }
}

TEST(Energy, SymplecticEulerConservesItsModifiedEnergyOverAMillionSteps) {
    const double m = 1, k = 100, dt = 0.01;
    sim::Ensemble e;
    e.add(1, 0, m, k, 0);
    e.add(-0.4, 7, m, k, 0);
    std::vector<double> start;
    for (std::size_t i = 0; i < e.size(); ++i) {
        start.push_back(analysis::symplectic_euler_modified_energy(m, k, dt, e.q[i], e.v[i]));
    }
    sim::RunParams rp;
    rp.dt = dt;
    rp.steps = 1'000'000;
    sim::run(*sim::find_scheme("symplectic-euler"), e, rp);
    for (std::size_t i = 0; i < e.size(); ++i) {
        const double end = analysis::symplectic_euler_modified_energy(m, k, dt, e.q[i], e.v[i]);
        EXPECT_NEAR(end / start[i], 1.0, 1e-12);
        // the plain energy is not conserved: it oscillates by about dt omega / 2 = 5%
        EXPECT_GT(std::abs(analysis::energy(m, k, e.q[i], e.v[i]) / start[i] - 1), 1e-6);
    }
}

TEST(Energy, SymplecticEulerQConservesItsOwnModifiedEnergy) {
    const double m = 2, k = 18, dt = 0.05;
    sim::Ensemble e;
    e.add(0.5, 1, m, k, 0);
    const double start = analysis::symplectic_euler_q_modified_energy(m, k, dt, 0.5, 1);
    sim::RunParams rp;
    rp.dt = dt;
    rp.steps = 100'000;
    sim::run(*sim::find_scheme("symplectic-euler-q"), e, rp);
    EXPECT_NEAR(analysis::symplectic_euler_q_modified_energy(m, k, dt, e.q[0], e.v[0]) / start, 1.0,
                1e-12);
}

}  // namespace
}  // namespace phasespace

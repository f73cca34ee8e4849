// The modified energies symplectic Euler conserves, and the ellipses its orbits lie on.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/invariants.h"
#include "sim/registry.h"
#include "sim/run.h"

namespace phasespace {
namespace {

constexpr double kM = 2, kK = 50, kDt = 0.05;

/// The largest relative change of `form` over 500 steps of `scheme` from (1, 0.3).
double drift(const char* scheme, sim::ModifiedEnergy form) {
    sim::Ensemble e;
    e.add(1, 0.3, kM, kK, 0);
    sim::RunParams p;
    p.dt = kDt;
    p.steps = 500;
    sim::Trajectory t;
    sim::run(*sim::find_scheme(scheme), e, p, &t);
    const double e0 = analysis::modified_energy(form, kM, kK, kDt, t.q(0, 0), t.v(0, 0));
    double worst = 0;
    for (std::size_t s = 0; s < t.samples(); ++s) {
        const double es = analysis::modified_energy(form, kM, kK, kDt, t.q(0, s), t.v(0, s));
        worst = std::max(worst, std::abs(es / e0 - 1));
    }
    return worst;
}

TEST(Invariants, EachSymplecticEulerConservesTheFormTheRegistryNamesAndNotTheOther) {
    for (const char* name : {"symplectic-euler", "symplectic-euler-q"}) {
        const sim::ModifiedEnergy form = sim::find_scheme(name)->info().modified_energy;
        const sim::ModifiedEnergy other = form == sim::ModifiedEnergy::minus_qv
                                              ? sim::ModifiedEnergy::plus_qv
                                              : sim::ModifiedEnergy::minus_qv;
        EXPECT_LT(drift(name, form), 1e-12) << name;
        EXPECT_GT(drift(name, other), 1e-3) << name;
        EXPECT_GT(drift(name, sim::ModifiedEnergy::none), 1e-3) << name;
    }
}

TEST(Invariants, TheEllipseIsTheLevelSetThroughTheStart) {
    for (const auto form : {sim::ModifiedEnergy::minus_qv, sim::ModifiedEnergy::plus_qv}) {
        const glm::dvec2 start{0.7, -2.0};
        const double e0 = analysis::modified_energy(form, kM, kK, kDt, start.x, start.y);
        const auto pts = analysis::modified_energy_ellipse(form, kM, kK, kDt, start);
        ASSERT_EQ(pts.size(), 721u);
        for (const glm::dvec2 p : pts)
            EXPECT_NEAR(analysis::modified_energy(form, kM, kK, kDt, p.x, p.y), e0, 1e-12 * e0);
    }
}

}  // namespace
}  // namespace phasespace

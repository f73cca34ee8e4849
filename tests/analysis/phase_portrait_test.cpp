// The phase portrait of a general force law: equilibria and their classes against closed forms,
// nullclines on f = 0, streamlines deterministic and apart, level sets on their energy, the
// separatrix through the saddles, the reference solution and the Poincare section of a driven
// damped linear spring against its exact steady state.

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "analysis/phase_portrait.h"

namespace phasespace::analysis {
namespace {

using glm::dvec2;
constexpr double kPi = std::numbers::pi;

sim::Ensemble one_spring(const std::string& force, std::vector<std::vector<double>> params,
                         double m = 1, double k = 1, double c = 0,
                         std::vector<std::string> expression_params = {}, bool drive = false) {
    sim::Ensemble e;
    e.add(1, 0, m, k, c);
    e.force = sim::ForceLaw::make(force, std::move(expression_params), drive);
    e.p = std::move(params);
    return e;
}

sim::Ensemble pendulum(double c = 0) { return one_spring("pendulum", {{9.81}, {1}}, 1, 1, c); }
sim::Ensemble double_well() { return one_spring("duffing", {{2}}, 1, -1); }

TEST(Equilibria, PendulumCentresAtEvenMultiplesOfPiSaddlesAtOdd) {
    const std::vector<Equilibrium> eq = equilibria(pendulum(), 0, -7, 7);
    ASSERT_EQ(eq.size(), 5u);  // -2 pi, -pi, 0, pi, 2 pi
    for (std::size_t j = 0; j < eq.size(); ++j) {
        const int n = static_cast<int>(j) - 2;
        EXPECT_NEAR(eq[j].q, n * kPi, 1e-12);
        EXPECT_EQ(eq[j].kind, n % 2 == 0 ? EquilibriumKind::centre : EquilibriumKind::saddle);
        EXPECT_NEAR(eq[j].fq, -9.81 * std::cos(n * kPi), 1e-9);  // df/dq = -m g / L cos q
    }
}

TEST(Equilibria, DampedPendulumCentresBecomeStableFociOrNodes) {
    // tr J = -c / m, det J = g / L: a focus when c^2 < 4 g / L, a node beyond
    const auto focus = equilibria(pendulum(1), 0, -1, 1);
    ASSERT_EQ(focus.size(), 1u);
    EXPECT_EQ(focus[0].kind, EquilibriumKind::stable_focus);
    const auto node = equilibria(pendulum(7), 0, -1, 1);
    ASSERT_EQ(node.size(), 1u);
    EXPECT_EQ(node[0].kind, EquilibriumKind::stable_node);
}

TEST(Equilibria, DuffingDoubleWellSaddleAtZeroCentresAtRootOfMinusKOverBeta) {
    const auto eq = equilibria(double_well(), 0, -2, 2.1);
    ASSERT_EQ(eq.size(), 3u);
    const double r = std::sqrt(1.0 / 2.0);  // sqrt(-k / beta)
    EXPECT_NEAR(eq[0].q, -r, 1e-13);
    EXPECT_NEAR(eq[1].q, 0, 1e-13);
    EXPECT_NEAR(eq[2].q, r, 1e-13);
    EXPECT_EQ(eq[0].kind, EquilibriumKind::centre);
    EXPECT_EQ(eq[1].kind, EquilibriumKind::saddle);
    EXPECT_EQ(eq[2].kind, EquilibriumKind::centre);
}

TEST(Equilibria, VanDerPolOriginIsAnUnstableFocus) {
    // f = mu (1 - q^2) v - k q: tr J = mu, det J = k; mu = 1 < 2 sqrt(k): a focus
    const auto eq = equilibria(one_spring("van-der-pol", {{1}}), 0, -1, 1.3);
    ASSERT_EQ(eq.size(), 1u);
    EXPECT_EQ(eq[0].kind, EquilibriumKind::unstable_focus);
    const auto node = equilibria(one_spring("van-der-pol", {{3}}), 0, -1, 1.3);
    EXPECT_EQ(node[0].kind, EquilibriumKind::unstable_node);
}

TEST(LevelSet, CircleCrossingsLieOnTheCircleAndCloseIntoOneLoop) {
    const auto pts =
        level_set([](double x, double y) { return x * x + y * y; }, {-2, 2, -1.5, 1.5}, 41, 31, 1);
    ASSERT_GT(pts.size(), 40u);
    for (const dvec2 p : pts) {
        ASSERT_TRUE(std::isfinite(p.x));  // one closed chain: no break
        EXPECT_NEAR(std::hypot(p.x, p.y), 1, 1e-12);
    }
    EXPECT_EQ(pts.front(), pts.back());
}

TEST(Nullclines, PointsSatisfyFZeroAndTheVZeroLineSpansTheWindow) {
    const sim::Ensemble vdp = one_spring("van-der-pol", {{1.5}});
    const SpringLaw law(vdp, 0);
    const PhaseWindow w{-3, 3, -4, 4};
    const Nullclines n = nullclines(law, 0, w);
    ASSERT_EQ(n.v_zero.size(), 2u);
    EXPECT_EQ(n.v_zero[0], dvec2(-3, 0));
    EXPECT_EQ(n.v_zero[1], dvec2(3, 0));
    // f = 0: v = q / (mu (1 - q^2)), two branches and the asymptotes q = +-1 excluded
    std::size_t finite = 0;
    for (const dvec2 p : n.f_zero) {
        if (!std::isfinite(p.x)) continue;
        ++finite;
        EXPECT_NEAR(law.force(0, p.x, p.y), 0, 1e-9 * (1 + std::fabs(p.y)));
        EXPECT_NEAR(p.y * 1.5 * (1 - p.x * p.x), p.x, 1e-9 * (1 + std::fabs(p.y)));
    }
    EXPECT_GT(finite, 100u);
}

TEST(Nullclines, DrivenLawUsesThePanelTime) {
    // f = -k q + F0 cos(Omega t): f = 0 on q = F0 cos(Omega t) / k
    const sim::Ensemble e = one_spring("linear", {{0.5}, {2}}, 1, 2, 0, {}, true);
    const SpringLaw law(e, 0);
    const double t = 0.3;
    const Nullclines n = nullclines(law, t, {-1, 1, -1, 1}, 41, 41);
    const double q = 0.5 * std::cos(2 * t) / 2;
    for (const dvec2 p : n.f_zero) {
        if (std::isfinite(p.x)) {
            EXPECT_NEAR(p.x, q, 1e-12);
        }
    }
}

double min_separation_between_lines(const std::vector<std::vector<dvec2>>& lines,
                                    const PhaseWindow& w) {
    double best = 1e9;
    for (std::size_t a = 0; a < lines.size(); ++a)
        for (std::size_t b = a + 1; b < lines.size(); ++b)
            for (const dvec2 p : lines[a])
                for (const dvec2 q : lines[b])
                    best = std::min(
                        best, std::hypot((p.x - q.x) / (w.q1 - w.q0), (p.y - q.y) / (w.v1 - w.v0)));
    return best;
}

TEST(Streamlines, DeterministicApartAndFollowingTheField) {
    const sim::Ensemble e = pendulum(0.3);
    const SpringLaw law(e, 0);
    const PhaseWindow w{-4, 4, -8, 8};
    StreamlineParams prm;
    prm.separation = 0.1;
    const auto a = streamlines(law, 0, w, prm);
    const auto b = streamlines(law, 0, w, prm);
    ASSERT_GT(a.size(), 8u);
    EXPECT_EQ(a, b);
    // points of different lines are at least the stopping distance apart
    EXPECT_GE(min_separation_between_lines(a, w), prm.separation * prm.stop_ratio - 1e-12);
    // each step goes along the field (forward in time) and stays in the window
    for (const auto& line : a)
        for (std::size_t s = 0; s + 1 < line.size(); ++s) {
            const dvec2 d = line[s + 1] - line[s];
            const dvec2 mid = 0.5 * (line[s] + line[s + 1]);
            const dvec2 r = law.rate(0, mid.x, mid.y);
            const double sq = w.q1 - w.q0, sv = w.v1 - w.v0;
            const double cosine = (d.x / sq * r.x / sq + d.y / sv * r.y / sv) /
                                  (std::hypot(d.x / sq, d.y / sv) * std::hypot(r.x / sq, r.y / sv));
            EXPECT_GT(cosine, 0.99);
            EXPECT_TRUE(line[s].x >= w.q0 && line[s].x <= w.q1);
        }
}

TEST(EnergyLevels, LevelSetPointsHaveThatEnergy) {
    const sim::Ensemble e = double_well();
    const SpringLaw law(e, 0);
    const PhaseWindow w{-2, 2, -2, 2};
    const std::vector<double> levels = energy_levels(law, w, 6);
    ASSERT_EQ(levels.size(), 6u);
    EXPECT_TRUE(std::is_sorted(levels.begin(), levels.end()));
    for (double level : levels) {
        const auto pts = energy_level_set(law, w, level);
        ASSERT_FALSE(pts.empty());
        for (const dvec2 p : pts) {
            if (!std::isfinite(p.x)) continue;
            // V = k q^2 / 2 + beta q^4 / 4, E = m v^2 / 2 + V, computed here by hand
            const double en = 0.5 * p.y * p.y - 0.5 * p.x * p.x + 0.5 * p.x * p.x * p.x * p.x;
            EXPECT_NEAR(en, level, 1e-10);
        }
    }
}

TEST(EnergyLevels, AnExpressionsQuadratureGivesThePresetsLevelSets) {
    const sim::Ensemble preset = double_well();
    const sim::Ensemble expr = one_spring("-k*q - beta*q^3", {{2}}, 1, -1, 0, {"beta"});
    const PhaseWindow w{-2, 2, -2, 2};
    const SpringLaw a(preset, 0), b(expr, 0);
    const std::vector<double> la = energy_levels(a, w, 4), lb = energy_levels(b, w, 4);
    ASSERT_EQ(la.size(), lb.size());
    for (std::size_t j = 0; j < la.size(); ++j) {
        EXPECT_NEAR(la[j], lb[j], 1e-9);
        const auto pa = energy_level_set(a, w, la[j], 41, 41);
        const auto pb = energy_level_set(b, w, la[j], 41, 41);
        ASSERT_EQ(pa.size(), pb.size());
        for (std::size_t k = 0; k < pa.size(); ++k) {
            if (!std::isfinite(pa[k].x)) continue;
            EXPECT_NEAR(pa[k].x, pb[k].x, 1e-8);
            EXPECT_NEAR(pa[k].y, pb[k].y, 1e-8);
        }
    }
}

TEST(EnergyLevels, NoneForAVelocityDependentLaw) {
    const sim::Ensemble e = one_spring("van-der-pol", {{1}});
    EXPECT_TRUE(energy_levels(SpringLaw(e, 0), {-1, 1, -1, 1}).empty());
    EXPECT_TRUE(separatrices(e, 0, {-1, 1, -1, 1}).empty());
}

TEST(Separatrices, PendulumEyeThroughBothSaddlesAtEnergyTwoMgL) {
    const sim::Ensemble e = pendulum();
    const PhaseWindow w{-4, 4, -8, 8};
    const auto seps = separatrices(e, 0, w);
    ASSERT_EQ(seps.size(), 1u);  // -pi and pi at one energy
    EXPECT_NEAR(seps[0].energy, 2 * 9.81, 1e-12);
    ASSERT_EQ(seps[0].saddles.size(), 2u);
    EXPECT_NEAR(seps[0].saddles[0], -kPi, 1e-12);
    EXPECT_NEAR(seps[0].saddles[1], kPi, 1e-12);
    // v = +-2 sqrt(g / L) cos(q / 2) on the eye; it passes within a grid cell of the saddles
    double nearest_saddle = 1e9;
    for (const dvec2 p : seps[0].points) {
        if (!std::isfinite(p.x)) continue;
        EXPECT_NEAR(std::fabs(p.y), 2 * std::sqrt(9.81) * std::fabs(std::cos(p.x / 2)), 1e-6);
        nearest_saddle = std::min(nearest_saddle, std::hypot(p.x - kPi, p.y));
    }
    EXPECT_LT(nearest_saddle, 8.0 / 120);
}

TEST(Separatrices, DuffingFigureEightThroughTheOrigin) {
    const auto seps = separatrices(double_well(), 0, {-2, 2, -2, 2});
    ASSERT_EQ(seps.size(), 1u);
    EXPECT_EQ(seps[0].energy, 0);
    // the figure eight v^2 = q^2 - q^4 reaches q = +-1 (sqrt(2 (-k) / beta) = 1)
    double qmax = 0;
    for (const dvec2 p : seps[0].points)
        if (std::isfinite(p.x)) qmax = std::max(qmax, std::fabs(p.x));
    EXPECT_NEAR(qmax, 1, 1e-3);
}

TEST(Wrap, AnglesIntoMinusPiPiAndABreakAtEachJump) {
    EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);
    EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);
    EXPECT_NEAR(wrap_angle(3 * kPi + 0.5), -kPi + 0.5, 1e-12);
    EXPECT_NEAR(wrap_angle(-0.25), -0.25, 0);
    const auto w = wrap_orbit({{3.0, 1}, {3.2, 1}, {3.4, 1}});
    ASSERT_EQ(w.size(), 4u);
    EXPECT_TRUE(std::isnan(w[1].x));
    EXPECT_NEAR(w[2].x, 3.2 - 2 * kPi, 1e-12);
}

TEST(Reference, LinearSpringAgainstTheExactSolution) {
    // undamped k = m = 1 from (1, 0): q = cos t, v = -sin t
    const sim::Ensemble e = one_spring("linear", {{0}, {1}}, 1, 1, 0, {}, true);
    const PhaseWindow w{-1.5, 1.5, -1.5, 1.5};
    const Reference r = reference_solution(e, 0, 1, 0, 20, w, {.samples = 201});
    EXPECT_TRUE(r.converged);
    EXPECT_LE(r.deviation, 1e-3);
    ASSERT_EQ(r.orbit.size(), 201u);
    for (std::size_t s = 0; s < r.orbit.size(); ++s) {
        const double t = 20.0 * static_cast<double>(s) / 200;
        EXPECT_NEAR(r.orbit[s].x, std::cos(t), 1e-6);
        EXPECT_NEAR(r.orbit[s].y, -std::sin(t), 1e-6);
    }
}

TEST(Reference, StopsAtItsStepCapAndSaysItDidNotConverge) {
    // a tolerance no RK4 run reaches; the cap stops the halvings at 4 x 200 steps
    const sim::Ensemble e = one_spring("linear", {{0}, {1}}, 1, 1, 0, {}, true);
    const PhaseWindow w{-1.5, 1.5, -1.5, 1.5};
    const Reference r =
        reference_solution(e, 0, 1, 0, 20, w, {.tolerance = 0, .max_steps = 8000, .samples = 201});
    EXPECT_FALSE(r.converged);
    EXPECT_DOUBLE_EQ(r.dt, 0.1 / 40);  // dt_start 0.01 = 0.1 / 10, halved twice
    EXPECT_GT(r.deviation, 0);
}

TEST(Poincare, DrivenDampedLinearSpringConvergesToTheExactSteadyState) {
    // m q'' + c q' + k q = F0 cos(Omega t): steady state Re(X e^{i Omega t}),
    // X = F0 / (k - m Omega^2 + i c Omega); at t = 2 pi n / Omega: (Re X, -Omega Im X)
    const double m = 1, k = 4, c = 0.4, F0 = 0.7, Om = 1.3;
    const sim::Ensemble e = one_spring("linear", {{F0}, {Om}}, m, k, c, {}, true);
    const std::complex<double> X = F0 / std::complex<double>(k - m * Om * Om, c * Om);
    const auto pts = poincare_section(e, 0, 1, 0, Om, 0, 60);
    ASSERT_EQ(pts.size(), 60u);
    EXPECT_EQ(pts[0], dvec2(1, 0));
    const double err_first = std::hypot(pts[1].x - X.real(), pts[1].y + Om * X.imag());
    const double err_last = std::hypot(pts[59].x - X.real(), pts[59].y + Om * X.imag());
    EXPECT_GT(err_first, 0.1);
    // the transient decays as exp(-c t / 2m): after 59 periods exp(-57) ~ 0
    EXPECT_LT(err_last, 1e-9);
}

}  // namespace
}  // namespace phasespace::analysis

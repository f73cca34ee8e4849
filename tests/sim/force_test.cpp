// General force laws: the expression parser and its derivatives, the presets against their
// formulas, every scheme family on f(t, q, v) (orders against an exact driven solution, energy
// of a symplectic scheme on the pendulum, Newton's quadratic convergence and its failure).

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"
#include "sim/expression.h"
#include "sim/force.h"
#include "sim/force_step.h"
#include "sim/initial_conditions.h"
#include "sim/registry.h"
#include "sim/run.h"

namespace phasespace::sim {
namespace {

const std::vector<std::string> kNames = {"t", "q", "v", "beta"};

std::size_t error_column(const std::string& text) {
    try {
        parse_expression(text, kNames);
    } catch (const ExpressionError& e) {
        return e.column;
    }
    return 0;
}

TEST(Expression, SyntaxErrorsNameTheColumnInsideTheExpression) {
    EXPECT_EQ(error_column("q + * v"), 5u);
    EXPECT_EQ(error_column("-q*(v + 1"), 10u);
    EXPECT_EQ(error_column("q $ v"), 3u);
    EXPECT_EQ(error_column(""), 1u);
    EXPECT_EQ(error_column("sin(q))"), 7u);
}

TEST(Expression, UnknownNamesListWhatIsAllowed) {
    try {
        parse_expression("-q - gamma*v", kNames);
        FAIL();
    } catch (const ExpressionError& e) {
        EXPECT_EQ(e.column, 6u);
        EXPECT_NE(std::string(e.what()).find("unknown name 'gamma' (allowed: t, q, v, beta, pi)"),
                  std::string::npos)
            << e.what();
    }
    try {
        parse_expression("sinc(q)", kNames);
        FAIL();
    } catch (const ExpressionError& e) {
        EXPECT_NE(std::string(e.what()).find("unknown function 'sinc' (allowed: sin, cos"),
                  std::string::npos)
            << e.what();
    }
}

TEST(Expression, LongerThanTheLimitIsRefused) {
    std::string text = "q";
    while (text.size() + 2 <= kMaxExpressionLength) text += "+q";
    EXPECT_NO_THROW(parse_expression(text, kNames));
    EXPECT_THROW(parse_expression(text + "+q", kNames), ExpressionError);
}

TEST(Expression, PrecedenceAndAssociativity) {
    const std::vector<double> x = {0, 3, 0, 0};
    EXPECT_EQ(evaluate(*parse_expression("-q^2", kNames), x), -9);
    EXPECT_EQ(evaluate(*parse_expression("2^3^2", kNames), x), 512);
    EXPECT_EQ(evaluate(*parse_expression("8/2/2", kNames), x), 2);
    EXPECT_EQ(evaluate(*parse_expression("1 - 2 - 3", kNames), x), -4);
    EXPECT_EQ(evaluate(*parse_expression("2*-q", kNames), x), -6);
}

TEST(Expression, SymbolicDerivativesMatchCentralDifferences) {
    const char* texts[] = {"-q - 0.3*v - beta*q^3 + 0.5*cos(1.2*t)", "beta*(1 - q^2)*v - q",
                           "-sin(q)*exp(-v^2) + tanh(q*v)/(1 + q^2)",
                           "sqrt(1 + q^2)*atan(v) - log(2 + cos(q))*q^v",
                           "-2*beta*exp(-q)*(1 - exp(-q)) + abs(q)*sinh(v/3) - cosh(q/4)"};
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    for (const char* text : texts) {
        const ExprPtr f = parse_expression(text, kNames);
        const ExprPtr fq = differentiate(f, 1), fv = differentiate(f, 2);
        for (int trial = 0; trial < 50; ++trial) {
            std::vector<double> x = {u(rng), u(rng), u(rng), 0.5 + 0.25 * u(rng)};
            if (std::string(text).find("q^v") != std::string::npos) x[1] = std::fabs(x[1]) + 0.2;
            for (std::size_t slot : {std::size_t{1}, std::size_t{2}}) {
                const double h = 1e-5;
                std::vector<double> a = x, b = x;
                a[slot] += h, b[slot] -= h;
                const double numeric = (evaluate(*f, a) - evaluate(*f, b)) / (2 * h);
                const double symbolic = evaluate(slot == 1 ? *fq : *fv, x);
                EXPECT_NEAR(symbolic, numeric, 1e-7 * (1 + std::fabs(numeric)))
                    << text << " d/d" << kNames[slot] << " at q = " << x[1] << ", v = " << x[2];
            }
        }
    }
}

/// The evaluator's f, df/dq, df/dv at n random springs.
struct Sampled {
    std::vector<double> f, fq, fv;
};

Sampled sample(const ForceLaw& law, std::uint64_t seed, std::size_t n = 200) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-2, 2), pos(0.5, 2);
    std::vector<double> q(n), v(n), m(n), k(n), c(n);
    std::vector<std::vector<double>> p(law.params().size(), std::vector<double>(n));
    for (std::size_t i = 0; i < n; ++i) {
        q[i] = u(rng), v[i] = u(rng), m[i] = pos(rng), k[i] = u(rng), c[i] = pos(rng);
        for (auto& col : p) col[i] = pos(rng);
    }
    ForceColumns cols{.m = m.data(), .k = k.data(), .c = c.data(), .p = {}};
    for (auto& col : p) cols.p.push_back(col.data());
    auto eval = law.evaluator();
    eval->bind(cols, n);
    Sampled s{std::vector<double>(n), std::vector<double>(n), std::vector<double>(n)};
    eval->force(0.7, q.data(), v.data(), s.f.data());
    eval->jacobian(0.7, q.data(), v.data(), s.fq.data(), s.fv.data());
    return s;
}

TEST(ForceLaw, PresetsEqualTheirExpressions) {
    for (const char* name : {"linear", "duffing", "pendulum", "van-der-pol", "morse"}) {
        for (bool drive : {false, true}) {
            const ForcePtr preset = ForceLaw::make(name, {}, drive);
            std::vector<std::string> names;
            for (const ForceParam& p : preset->params()) names.push_back(p.name);
            const ForcePtr expr = ForceLaw::make(preset->formula(), names);
            ASSERT_EQ(expr->preset(), ForcePreset::expression);
            const Sampled a = sample(*preset, 11), b = sample(*expr, 11);
            for (std::size_t i = 0; i < a.f.size(); ++i) {
                EXPECT_NEAR(a.f[i], b.f[i], 1e-12 * (1 + std::fabs(a.f[i]))) << name << " " << i;
                EXPECT_NEAR(a.fq[i], b.fq[i], 1e-12 * (1 + std::fabs(a.fq[i]))) << name;
                EXPECT_NEAR(a.fv[i], b.fv[i], 1e-12 * (1 + std::fabs(a.fv[i]))) << name;
            }
        }
    }
}

TEST(ForceLaw, VelocityAndTimeDependence) {
    EXPECT_FALSE(ForceLaw::make("duffing")->depends_on_v());
    EXPECT_TRUE(ForceLaw::make("van-der-pol")->depends_on_v());
    EXPECT_TRUE(ForceLaw::make("pendulum", {}, true)->depends_on_t());
    EXPECT_TRUE(ForceLaw::make("-q - 0.1*v")->depends_on_v());
    EXPECT_TRUE(ForceLaw::make("-q^3")->conservative());
    EXPECT_THROW(ForceLaw::make("-q", {"sin"}), InvalidInput);
    EXPECT_THROW(ForceLaw::make("-q", {"k"}), InvalidInput);
    EXPECT_THROW(ForceLaw::make("-q", {}, true), InvalidInput);
}

TEST(ForceLaw, PotentialByQuadratureMatchesTheClosedForm) {
    const ForcePtr preset = ForceLaw::make("duffing");
    const ForcePtr expr = ForceLaw::make("-k*q - beta*q^3", {"beta"});
    const ForcePtr pend = ForceLaw::make("pendulum");
    const ForcePtr pend_expr = ForceLaw::make("-m*g/L*sin(q)", {"g", "L"});
    for (double q : {-2.0, -0.3, 0.0, 0.7, 3.1}) {
        const std::vector<double> x = {0, q, 0, 1.5, -2, 0.1, 0.8};
        EXPECT_NEAR(*preset->potential(q, x), -q * q + 0.2 * q * q * q * q, 1e-12);
        EXPECT_NEAR(*expr->potential(q, x), *preset->potential(q, x), 1e-10);
        const std::vector<double> y = {0, q, 0, 2, 1, 0, 9.81, 1.5};
        EXPECT_NEAR(*pend->potential(q, y), 2 * 9.81 / 1.5 * (1 - std::cos(q)), 1e-12);
        EXPECT_NEAR(*pend_expr->potential(q, y), *pend->potential(q, y), 1e-10);
    }
    EXPECT_FALSE(ForceLaw::make("van-der-pol")->potential(1, std::vector<double>(7)).has_value());
}

/// The exact solution of m q'' + c q' + k q = F0 cos(W t), q(0) = q0, v(0) = v0 (underdamped).
std::pair<double, double> driven_exact(double m, double k, double c, double f0, double w, double q0,
                                       double v0, double t) {
    const double a11 = k - m * w * w, a12 = c * w;
    const double det = a11 * a11 + a12 * a12;
    const double A = f0 * a11 / det, B = f0 * a12 / det;
    const double g = c / (2 * m), wd = std::sqrt(k / m - g * g);
    const double c1 = q0 - A, c2 = (v0 + g * c1 - B * w) / wd;
    const double e = std::exp(-g * t), cs = std::cos(wd * t), sn = std::sin(wd * t);
    const double q = e * (c1 * cs + c2 * sn) + A * std::cos(w * t) + B * std::sin(w * t);
    const double v = e * (-g * (c1 * cs + c2 * sn) + wd * (-c1 * sn + c2 * cs)) -
                     A * w * std::sin(w * t) + B * w * std::cos(w * t);
    return {q, v};
}

Ensemble driven_spring() {
    const ForcePtr law = ForceLaw::make("-k*q - c*v + F0*cos(Omega*t)", {"F0", "Omega"});
    return make_ensemble({{1, 0}}, {1}, {4}, {0.5}, law, {{1}, {1.3}});
}

double driven_error(const Scheme& s, double dt, double duration) {
    Ensemble e = driven_spring();
    RunParams p;
    p.dt = dt;
    p.steps = std::llround(duration / dt);
    p.threads = 1;
    run(s, e, p);
    const auto [q, v] = driven_exact(1, 4, 0.5, 1, 1.3, 1, 0, duration);
    return std::hypot(e.q[0] - q, e.v[0] - v);
}

TEST(GeneralForce, DrivenDampedSpringConvergesAtEachSchemesOrder) {
    struct Case {
        const char* scheme;
        double dt;
        int order;
    };
    for (const Case& c :
         {Case{"forward-euler", 2e-3, 1}, Case{"heun", 1e-2, 2}, Case{"midpoint", 1e-2, 2},
          Case{"ralston", 1e-2, 2}, Case{"rk3", 1e-2, 3}, Case{"rk4", 2e-2, 4},
          Case{"rk38", 2e-2, 4}, Case{"symplectic-euler", 2e-3, 1}, Case{"backward-euler", 2e-3, 1},
          Case{"implicit-midpoint", 1e-2, 2}, Case{"velocity-verlet", 1e-2, 2},
          Case{"yoshida4", 2e-2, 4}}) {
        const SchemePtr s = find_scheme(c.scheme);
        const double e1 = driven_error(*s, c.dt, 2), e2 = driven_error(*s, c.dt / 2, 2);
        const double observed = std::log2(e1 / e2);
        EXPECT_NEAR(observed, c.order, 0.15) << c.scheme << ": errors " << e1 << ", " << e2;
    }
}

TEST(GeneralForce, LinearLawThroughTheGeneralPathMatchesTheKernels) {
    for (const char* name : {"forward-euler", "heun", "rk4", "symplectic-euler",
                             "symplectic-euler-q", "backward-euler", "implicit-midpoint"}) {
        const SchemePtr s = find_scheme(name);
        Ensemble linear = make_ensemble({{1, 0.5}, {-0.3, 2}}, {1.5}, {100}, {0.2});
        Ensemble general = make_ensemble({{1, 0.5}, {-0.3, 2}}, {1.5}, {100}, {0.2},
                                         ForceLaw::make("-k*q - c*v"), {});
        ASSERT_TRUE(general.general_force());
        RunParams p;
        p.dt = 0.01;
        p.steps = 500;
        run(*s, linear, p);
        run(*s, general, p);
        for (std::size_t i = 0; i < 2; ++i) {
            EXPECT_NEAR(general.q[i], linear.q[i], 1e-11) << name;
            EXPECT_NEAR(general.v[i], linear.v[i], 1e-10) << name;
        }
    }
}

TEST(GeneralForce, PendulumEnergyUnderVerletStaysBoundedOver1e4Periods) {
    // m = g = L = 1, amplitude 1 rad: period 6.7 s; dt = 0.1, 1e4 periods
    Ensemble e = make_ensemble({{1, 0}}, {1}, {1}, {0}, ForceLaw::make("pendulum"), {{1}, {1}});
    const double e0 = 1 - std::cos(1.0);
    RunParams p;
    p.dt = 0.1;
    p.steps = 670000;
    p.every = 10;
    p.threads = 1;
    Trajectory traj;
    run(*find_scheme("velocity-verlet"), e, p, &traj);
    double first = 0, all = 0;
    for (std::size_t s = 0; s < traj.samples(); ++s) {
        const double q = traj.q(0, s), v = traj.v(0, s);
        const double err = std::fabs(0.5 * v * v + 1 - std::cos(q) - e0);
        all = std::max(all, err);
        if (s < traj.samples() / 100) first = std::max(first, err);
    }
    EXPECT_GT(first, 0);
    EXPECT_LT(all, 1e-2 * e0);    // O(dt^2), small
    EXPECT_LT(all, 1.2 * first);  // the first 100 periods already reach the bound
}

TEST(GeneralForce, NewtonConvergesQuadratically) {
    // a stiff Duffing spring at a large step: several iterations are needed
    Ensemble e = make_ensemble({{1.5, 2}}, {1}, {10}, {0.5}, ForceLaw::make("duffing"), {{50}});
    std::vector<double> trace;
    auto eval = e.force->evaluator();
    ForceColumns cols{.m = e.m.data(), .k = e.k.data(), .c = e.c.data(), .p = {e.p[0].data()}};
    eval->bind(cols, 1);
    std::int64_t nonfinite = -1;
    const ForceStepParams p{.dt = 0.05, .first_step = 0, .steps = 1};
    const auto failed =
        advance_force_block(find_scheme("backward-euler")->info().method, *eval, e.m.data(), 1,
                            e.q.data(), e.v.data(), p, nullptr, &nonfinite, nullptr, &trace);
    ASSERT_FALSE(failed);
    ASSERT_GE(trace.size(), 4u);
    std::string seen;
    for (double r : trace) seen += std::to_string(r) + " ";
    int checked = 0;
    for (std::size_t i = 0; i + 1 < trace.size(); ++i) {
        // the asymptotic range, above the rounding floor
        if (trace[i] > 1e-2 || trace[i + 1] < 1e-13) continue;
        // quadratic: r_{i+1} ~ C r_i^2, the exponent log r_{i+1} / log r_i near 2 or above
        EXPECT_LT(trace[i + 1], 10 * trace[i] * trace[i]) << seen;
        EXPECT_GT(std::log(trace[i + 1]) / std::log(trace[i]), 1.8) << seen;
        ++checked;
    }
    EXPECT_GE(checked, 1) << seen;
    EXPECT_LE(trace.back(), 1e-12 * std::max(1.0, std::fabs(e.v[0])));
}

TEST(GeneralForce, NewtonFailureNamesSpringStepAndResidual) {
    Ensemble e =
        make_ensemble({{0, 0}, {1.5, 2}}, {1}, {10}, {0}, ForceLaw::make("duffing"), {{50}});
    RunParams p;
    p.dt = 0.05;
    p.steps = 10;
    p.newton_iterations = 1;
    try {
        run(*find_scheme("backward-euler"), e, p);
        FAIL();
    } catch (const NumericalFailure& err) {
        const std::string m = err.what();
        EXPECT_EQ(err.exit_code(), 1);
        EXPECT_NE(m.find("Newton's method did not converge at spring 1, step 1"), std::string::npos)
            << m;
        EXPECT_NE(m.find("residual"), std::string::npos) << m;
    }
}

TEST(GeneralForce, ExpressionsWithConstantDerivativesStepAsTheirPreset) {
    // df/dv = 0 and df/dq of a constant k: column programs of constant expressions
    for (const char* name : {"backward-euler", "implicit-midpoint", "rk4", "yoshida4"}) {
        Ensemble preset =
            make_ensemble({{1, 0}, {-2, 1}}, {1}, {1}, {0}, ForceLaw::make("duffing"), {{1}});
        Ensemble expr =
            make_ensemble({{1, 0}, {-2, 1}}, {1}, {1}, {0}, ForceLaw::make("-q - q^3"), {});
        RunParams p;
        p.dt = 0.05;
        p.steps = 200;
        run(*find_scheme(name), preset, p);
        run(*find_scheme(name), expr, p);
        for (std::size_t i = 0; i < 2; ++i) {
            EXPECT_NEAR(expr.q[i], preset.q[i], 1e-11) << name;
            EXPECT_NEAR(expr.v[i], preset.v[i], 1e-11) << name;
        }
    }
}

TEST(GeneralForce, NonFiniteInitialForceIsRefused) {
    Ensemble e = make_ensemble({{0, 0}, {1, 0}}, {1}, {1}, {0}, ForceLaw::make("-1/q"), {});
    RunParams p;
    EXPECT_THROW(run(*find_scheme("rk4"), e, p), InvalidInput);
}

TEST(GeneralForce, SameBitsWhateverTheThreadCount) {
    const ForcePtr law = ForceLaw::make("beta*(1 - q^2)*v - k*q + 0.2*cos(t)", {"beta"});
    const auto states = grid_points(20, 30, {-2, 2, -2, 2});
    const Ensemble initial = make_ensemble(states, {1}, {1}, {0}, law, {{0.5, 1.5}});
    ASSERT_EQ(initial.size(), 1200u);
    for (const char* name : {"rk4", "implicit-midpoint", "yoshida4"}) {
        Ensemble a = initial, b = initial;
        RunParams p;
        p.dt = 0.01;
        p.steps = 300;
        p.threads = 1;
        run(*find_scheme(name), a, p);
        p.threads = 3;
        run(*find_scheme(name), b, p);
        EXPECT_EQ(a.q, b.q) << name;
        EXPECT_EQ(a.v, b.v) << name;
    }
}

TEST(GeneralForce, FusedStepsEqualTheColumnPathBitForBit) {
    // a spring whose sin or exp argument is past the kernels' range sends its whole block of
    // 256 through the column path (sin_columns, exp_columns): its neighbours' bits must not move
    const std::vector<PhasePoint> states = {{0.5, 0.1}, {-2, 1}, {3, -0.5}, {0.1, 4}};
    struct Case {
        const char* law;
        std::vector<std::vector<double>> params;
        PhasePoint far;
    };
    const Case cases[] = {{"pendulum", {{9.81}, {1}}, {1e6, 0}}, {"morse", {{1}, {1}}, {800, 0}}};
    for (const Case& c : cases) {
        for (const char* name :
             {"rk4", "heun", "rk3", "symplectic-euler", "symplectic-euler-q", "yoshida4"}) {
            const ForcePtr law = ForceLaw::make(c.law);
            Ensemble alone = make_ensemble(states, {1}, {1}, {0.0}, law, c.params);
            std::vector<PhasePoint> with_far = states;
            with_far.push_back(c.far);
            Ensemble mixed = make_ensemble(with_far, {1}, {1}, {0.0}, law, c.params);
            RunParams p;
            p.dt = 0.01;
            p.steps = 700;  // chunks of 256 steps and a remainder
            run(*find_scheme(name), alone, p);
            run(*find_scheme(name), mixed, p);
            for (std::size_t i = 0; i < states.size(); ++i) {
                EXPECT_EQ(alone.q[i], mixed.q[i]) << c.law << " " << name << " " << i;
                EXPECT_EQ(alone.v[i], mixed.v[i]) << c.law << " " << name << " " << i;
            }
            // and the far spring itself follows libm there: it moved, and stayed finite
            EXPECT_TRUE(std::isfinite(mixed.q.back()) && std::isfinite(mixed.v.back())) << name;
        }
    }
}

TEST(GeneralForce, ChunkedAndPackedStepsEqualSingleStepsBitForBit) {
    // 40 states: the first 32 springs step as packs of 8 in registers (every preset: the
    // pendulum's and Morse's sin and exp on packs), the rest one by one; a drive with one Omega in
    // the block steps in chunks from one table of cosines. Against the same springs stepped one
    // step at a time (a second Omega in the block) and, without drive, against the first four alone
    // (no pack)
    std::vector<PhasePoint> states;
    for (int i = 0; i < 40; ++i) states.push_back({-1.9 + 0.1 * i, 1.2 - 0.07 * i});
    const std::vector<PhasePoint> four(states.begin(), states.begin() + 4);
    struct Case {
        const char* law;
        std::vector<std::vector<double>> params;  // the law's, then F0 and Omega with a drive
    };
    const Case cases[] = {{"linear", {}},
                          {"duffing", {{0.7}}},
                          {"van-der-pol", {{1.5}}},
                          {"pendulum", {{9.81}, {1}}},
                          {"morse", {{1}, {1.2}}}};
    for (const Case& c : cases) {
        for (const char* name :
             {"rk4", "heun", "rk3", "ralston", "forward-euler", "symplectic-euler",
              "symplectic-euler-q", "velocity-verlet", "yoshida4"}) {
            RunParams p;
            p.dt = 0.01;
            p.steps = 600;  // chunks of 256 steps and a remainder
            // undriven: packs against single springs
            const ForcePtr free = ForceLaw::make(c.law);
            Ensemble all = make_ensemble(states, {1}, {2}, {0.0}, free, c.params);
            Ensemble alone = make_ensemble(four, {1}, {2}, {0.0}, free, c.params);
            run(*find_scheme(name), all, p);
            run(*find_scheme(name), alone, p);
            for (std::size_t i = 0; i < four.size(); ++i) {
                EXPECT_EQ(all.q[i], alone.q[i]) << c.law << " " << name << " " << i;
                EXPECT_EQ(all.v[i], alone.v[i]) << c.law << " " << name << " " << i;
            }
            // driven: one Omega (chunks) against two (every step through drive_at)
            const ForcePtr driven = ForceLaw::make(c.law, {}, true);
            std::vector<std::vector<double>> one = c.params, two = c.params;
            one.push_back({0.4}), one.push_back({1.3});
            two.push_back({0.4}), two.push_back({1.3, 0.9});
            Ensemble chunked = make_ensemble(states, {1}, {2}, {0.0}, driven, one);
            Ensemble stepped = make_ensemble(states, {1}, {2}, {0.0}, driven, two);
            run(*find_scheme(name), chunked, p);
            run(*find_scheme(name), stepped, p);
            for (std::size_t i = 0; i < states.size(); ++i) {
                // Omega varies fastest: spring 2 i has state i and Omega = 1.3
                EXPECT_EQ(chunked.q[i], stepped.q[2 * i]) << c.law << " " << name << " " << i;
                EXPECT_EQ(chunked.v[i], stepped.v[2 * i]) << c.law << " " << name << " " << i;
            }
            EXPECT_NE(chunked.q[0], all.q[0]) << c.law << " " << name;  // the drive acted
        }
    }
}

TEST(GeneralForce, ChunksOfExplicitStepsNameTheStepAStateOverflows) {
    // v' = q^2 from q = 1: forward Euler's q, v pass the doubles' range at step 322;
    // the chunk of steps in which that happens is retaken step by step to name the step
    const ForcePtr law = ForceLaw::make("q^2");
    Ensemble e = make_ensemble({{1, 0}, {0, 0}}, {1}, {1}, {0.0}, law, {});
    RunParams p;
    p.dt = 0.01;
    p.steps = 2000;
    const RunResult r = run(*find_scheme("forward-euler"), e, p);
    double q = 1, v = 0;
    std::int64_t expected = -1;
    for (std::int64_t step = 1; step <= p.steps; ++step) {
        const double a = q * q;
        q = q + 0.01 * v, v = v + 0.01 * a;
        if (!(std::isfinite(q) && std::isfinite(v))) {
            expected = step;
            break;
        }
    }
    ASSERT_GT(expected, 256);  // past the first chunk
    EXPECT_EQ(r.nonfinite_step[0], expected);
    EXPECT_EQ(r.nonfinite_step[1], -1);
}

TEST(GeneralForce, ParametersVaryAcrossTheEnsembleLastFastest) {
    const Ensemble e = make_ensemble({{1, 0}, {2, 0}}, {1}, {1, 2}, {0}, ForceLaw::make("pendulum"),
                                     {{9, 10}, {1, 2, 3}});
    ASSERT_EQ(e.size(), 24u);
    EXPECT_EQ(e.p[0][0], 9);
    EXPECT_EQ(e.p[1][0], 1);
    EXPECT_EQ(e.p[1][1], 2);
    EXPECT_EQ(e.p[0][3], 10);
    EXPECT_EQ(e.k[6], 2);
    EXPECT_EQ(e.q[12], 2);
    EXPECT_THROW(make_ensemble({{1, 0}}, {1}, {1}, {0}, ForceLaw::make("pendulum"), {{9}}),
                 InvalidInput);
}

TEST(GeneralForce, ResumedPiecesKeepTheTimeOfADrivenLaw) {
    const SchemePtr s = find_scheme("rk4");
    Ensemble whole = driven_spring(), pieces = driven_spring();
    RunParams p;
    p.dt = 0.01;
    p.steps = 200;
    run(*s, whole, p);
    p.steps = 80;
    run(*s, pieces, p);
    p.steps = 120;
    p.first_step = 80;
    resume(*s, pieces, p);
    EXPECT_EQ(whole.q, pieces.q);
    EXPECT_EQ(whole.v, pieces.v);
}

}  // namespace
}  // namespace phasespace::sim

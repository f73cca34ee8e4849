// Yoshida 4 with damping: order 4 against the exact damped solution, no pole and no blow-up
// from c = 0 to strongly over-damped springs (the old implicit half kick divided by
// 1 + w0 dt c / (2 m), zero at dt c / m = 1.1748).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/exact.h"
#include "analysis/step_matrix.h"
#include "sim/registry.h"
#include "sim/run.h"

namespace phasespace {
namespace {

analysis::State run_yoshida(double m, double k, double c, analysis::State s, double dt,
                            long steps) {
    sim::Ensemble e;
    e.add(s.q, s.v, m, k, c);
    sim::RunParams p;
    p.dt = dt;
    p.steps = steps;
    p.threads = 1;
    sim::run(*sim::find_scheme("yoshida4"), e, p);
    return {e.q[0], e.v[0]};
}

double error_at(double m, double k, double c, double dt, double duration) {
    const analysis::State start{1, 0};
    const long steps = std::lround(duration / dt);
    const analysis::State got = run_yoshida(m, k, c, start, dt, steps);
    const analysis::State want = analysis::exact_state(m, k, c, start, duration);
    const double w = std::sqrt(k / m);
    return std::hypot(got.q - want.q, (got.v - want.v) / w);
}

TEST(Yoshida4Damped, ConvergesWithOrderFourAgainstTheExactDampedSolution) {
    // under-, critically and over-damped; omega dt from 0.05 down to 0.0125
    for (const double c : {1.0, 4.0, 20.0, 60.0}) {
        const double m = 1, k = 100, duration = 1;
        double previous = error_at(m, k, c, 0.005, duration);
        for (const double dt : {0.0025, 0.00125}) {
            const double e = error_at(m, k, c, dt, duration);
            const double order = std::log2(previous / e);
            EXPECT_NEAR(order, 4.0, 0.1) << "c = " << c << " dt = " << dt << " error " << e;
            previous = e;
        }
    }
}

TEST(Yoshida4Damped, NoBlowUpFromUndampedToStronglyOverdamped) {
    // dt = 0.01 on the default spring; c = 117.48 was the old pole (dt c / m = 1.1748)
    for (const double c : {0.0, 0.5, 5.0, 20.0, 50.0, 100.0, 117.48, 150.0, 300.0, 1000.0}) {
        const analysis::State end = run_yoshida(1, 100, c, {1, 0}, 0.01, 1000);
        const double amplitude = std::hypot(end.q, end.v / 10);
        EXPECT_TRUE(std::isfinite(amplitude)) << c;
        EXPECT_LE(amplitude, 1.0 + 1e-3)
            << "c = " << c;  // bounded by the start (Yoshida: 1e-4 ripple)
        const auto a = analysis::analyse_step(*sim::find_scheme("yoshida4"), 0.01, 1, 100, c);
        EXPECT_LE(a.spectral_radius, 1.0) << c;
        if (c > 0) {
            EXPECT_EQ(a.verdict, analysis::Verdict::spirals_in) << c;
        }
        // the area factor is exactly exp(-dt c / m): every kick scales area by exp(-h c / m)
        EXPECT_NEAR(a.determinant, std::exp(-0.01 * c), 1e-15 + 1e-12 * std::exp(-0.01 * c)) << c;
    }
}

}  // namespace
}  // namespace phasespace

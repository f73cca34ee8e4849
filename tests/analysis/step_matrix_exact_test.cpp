// analyse_step against an independent exact computation (exact_step_reference.h) for every
// built-in scheme at the edges: omega dt = 1 and 2, tiny dt, beyond the stability limits, the
// old Yoshida damping pole, and light, critical, over- and very over-damped springs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "analysis/step_matrix.h"
#include "exact_step_reference.h"
#include "sim/registry.h"

namespace phasespace {
namespace {

using test::exact::Rational;

struct Edge {
    const char* label;
    Rational dt, m, k, c;
};

Rational r(long p, long q = 1) { return Rational(p) / Rational(q); }

const Edge kEdges[] = {
    {"omega_dt_1", r(1, 10), r(1), r(100), r(0)},
    {"omega_dt_2_binary", r(1, 4), r(1), r(64), r(0)},
    {"omega_dt_2_decimal", r(1, 5), r(1), r(100), r(0)},
    {"default", r(1, 100), r(1), r(100), r(0)},
    {"tiny_dt_rk4", r(1, 1000), r(1), r(100), r(0)},
    {"tiny_dt_heun", r(1, 10000), r(1), r(100), r(0)},
    {"beyond_limits", r(3, 10), r(1), r(100), r(0)},
    {"yoshida_limit_below", r(157, 1000), r(1), r(100), r(0)},
    {"yoshida_limit_above", r(158, 1000), r(1), r(100), r(0)},
    {"rk4_limit_above", r(283, 1000), r(1), r(100), r(0)},
    {"light_damping", r(1, 100), r(2), r(50), r(1, 2)},
    {"old_yoshida_pole", r(1, 100), r(1), r(100), r(11748, 100)},
    {"critical", r(1, 100), r(1), r(100), r(20)},
    {"over_damped", r(1, 100), r(1), r(100), r(50)},
    {"very_over_damped", r(1, 100), r(1), r(100), r(1000)},
};

double to_double(const Rational& x) { return x.convert_to<double>(); }

/// Relative agreement with an absolute floor (the long double evaluation carries ~1e-19).
void expect_close(double got, double want, const std::string& what) {
    EXPECT_NEAR(got, want, 1e-6 * std::abs(want) + 1e-18) << what;
}

TEST(StepMatrixExact, EveryBuiltinSchemeAgreesAtTheEdges) {
    int compared = 0;
    for (const sim::SchemePtr& s : sim::builtin_schemes()) {
        const std::string name = s->info().name;
        for (const Edge& e : kEdges) {
            const std::string what = name + " at " + e.label;
            const auto want = test::exact::analyse_scheme(name, e.dt, e.m, e.k, e.c);
            const auto got = analysis::analyse_step(*s, to_double(e.dt), to_double(e.m),
                                                    to_double(e.k), to_double(e.c));
            EXPECT_EQ(std::string(analysis::verdict_name(got.verdict)),
                      test::exact::verdict_name(want.verdict))
                << what;
            expect_close(got.det_minus_one, want.det_minus_one, what + ": det M - 1");
            expect_close(got.radius_minus_one, want.radius_minus_one, what + ": radius - 1");
            ASSERT_EQ(got.period_error.has_value(), want.period_error.has_value()) << what;
            if (want.period_error) {
                EXPECT_NEAR(*got.period_error, *want.period_error, 1e-12) << what;
                EXPECT_NEAR(*got.frequency_error, *want.frequency_error, 1e-12) << what;
            }
            ++compared;
        }
    }
    EXPECT_EQ(compared, 13 * static_cast<int>(std::size(kEdges)));
}

// The reference itself: the facts the issue states, decided in exact arithmetic.
TEST(StepMatrixExact, TheReferenceSaysWhatTheIssueSays) {
    using test::exact::Verdict;
    auto verdict = [](const char* n, const Rational& dt, const Rational& k, const Rational& c) {
        return test::exact::analyse_scheme(n, dt, r(1), k, c).verdict;
    };
    EXPECT_EQ(verdict("symplectic-euler", r(1, 5), r(100), r(0)), Verdict::grows_linearly);
    EXPECT_EQ(verdict("velocity-verlet", r(1, 5), r(100), r(0)), Verdict::grows_linearly);
    EXPECT_EQ(verdict("symplectic-euler", r(1, 10), r(100), r(0)), Verdict::closed);
    EXPECT_EQ(verdict("rk4", r(1, 1000), r(100), r(0)), Verdict::spirals_in);
    EXPECT_EQ(verdict("heun", r(1, 10000), r(100), r(0)), Verdict::spirals_out);
    EXPECT_EQ(verdict("yoshida4", r(157, 1000), r(100), r(0)), Verdict::closed);
    EXPECT_EQ(verdict("yoshida4", r(158, 1000), r(100), r(0)), Verdict::spirals_out);
    EXPECT_EQ(verdict("yoshida4", r(1, 100), r(100), r(11748, 100)), Verdict::spirals_in);
    const auto se = test::exact::analyse_scheme("symplectic-euler", r(1, 10), r(1), r(100), r(0));
    EXPECT_NEAR(*se.period_error, -0.0450703, 1e-7);
    const auto fe = test::exact::analyse_scheme("forward-euler", r(1, 10), r(1), r(100), r(0));
    EXPECT_NEAR(*fe.period_error, 0.2732395, 1e-7);
}

}  // namespace
}  // namespace phasespace

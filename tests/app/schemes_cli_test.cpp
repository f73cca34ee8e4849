// `phasespace schemes` (table and --json) against the independent exact analysis
// (tests/analysis/exact_step_reference.h) at the issue's edges.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "../analysis/exact_step_reference.h"
#include "cli_test.h"

namespace phasespace {
namespace {

using test::exact::Rational;
using ::testing::HasSubstr;

/// The table row of scheme `name`.
std::string row(const std::string& out, const std::string& name) {
    std::istringstream in(out);
    std::string line;
    while (std::getline(in, line))
        if (line.rfind(name + " ", 0) == 0) return line;
    return {};
}

nlohmann::json schemes_json(const std::string& args) {
    const auto r = test::run_phasespace("schemes --json " + args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(r.out);
}

struct Edge {
    const char* args;
    Rational dt, m, k, c;
};

Rational r(long p, long q = 1) { return Rational(p) / Rational(q); }

TEST(SchemesCli, JsonAgreesWithTheExactAnalysisAtTheEdges) {
    const Edge edges[] = {
        {"--dt 0.1", r(1, 10), r(1), r(100), r(0)},
        {"--dt 0.2", r(1, 5), r(1), r(100), r(0)},
        {"--dt 0.001", r(1, 1000), r(1), r(100), r(0)},
        {"--dt 0.0001", r(1, 10000), r(1), r(100), r(0)},
        {"--dt 0.01 --c 117.48", r(1, 100), r(1), r(100), r(11748, 100)},
        {"--dt 0.01 --c 20", r(1, 100), r(1), r(100), r(20)},
        {"--dt 0.01 --c 50", r(1, 100), r(1), r(100), r(50)},
        {"--dt 0.02 --c 2", r(1, 50), r(1), r(100), r(2)},
    };
    for (const Edge& e : edges) {
        const nlohmann::json j = schemes_json(e.args);
        ASSERT_EQ(j.at("schemes").size(), 13u) << e.args;
        for (const auto& s : j.at("schemes")) {
            const std::string name = s.at("name");
            const std::string what = name + " " + e.args;
            const auto want = test::exact::analyse_scheme(name, e.dt, e.m, e.k, e.c);
            EXPECT_EQ(s.at("verdict"), test::exact::verdict_name(want.verdict)) << what;
            const double det1 = s.at("det_minus_one"), rad1 = s.at("radius_minus_one");
            EXPECT_NEAR(det1, want.det_minus_one, 1e-6 * std::abs(want.det_minus_one) + 1e-30)
                << what;
            EXPECT_NEAR(rad1, want.radius_minus_one, 1e-6 * std::abs(want.radius_minus_one) + 1e-30)
                << what;
            if (want.period_error) {
                EXPECT_NEAR(s.at("period_error").get<double>(), *want.period_error, 1e-12) << what;
                EXPECT_NEAR(s.at("frequency_error").get<double>(), *want.frequency_error, 1e-12)
                    << what;
            } else {
                EXPECT_TRUE(s.at("period_error").is_null()) << what;
                EXPECT_TRUE(s.at("frequency_error").is_null()) << what;
            }
            EXPECT_FALSE(s.at("damping").get<std::string>().empty()) << what;
        }
    }
}

TEST(SchemesCli, TheIssuesOldNumbersAreGone) {
    // omega dt = 1: symplectic Euler's period is 4.5 % shorter (was "+0.047"), forward Euler's
    // 27 % longer (was "-0.21")
    const auto one = test::run_phasespace("schemes --dt 0.1");
    ASSERT_EQ(one.exit_code, 0) << one.err;
    EXPECT_THAT(row(one.out, "symplectic-euler"), HasSubstr(" -0.0450703 "));
    EXPECT_THAT(row(one.out, "forward-euler"), HasSubstr(" +0.27324 "));
    EXPECT_THAT(one.out, HasSubstr("period error = T_num / T_exact - 1"));
    // omega dt = 2: not "closed"
    const auto two = test::run_phasespace("schemes --dt 0.2");
    for (const char* n : {"symplectic-euler", "symplectic-euler-q", "velocity-verlet"})
        EXPECT_THAT(row(two.out, n), HasSubstr("grows linearly")) << n;
    // tiny dt: not "closed"
    EXPECT_THAT(row(test::run_phasespace("schemes --dt 0.001 -s rk4").out, "rk4"),
                HasSubstr("spirals in"));
    EXPECT_THAT(row(test::run_phasespace("schemes --dt 0.0001 -s heun").out, "heun"),
                HasSubstr("spirals out"));
    // critically damped: n/a
    EXPECT_THAT(row(test::run_phasespace("schemes --c 20 -s rk4").out, "rk4"), HasSubstr(" n/a "));
}

TEST(SchemesCli, ExplainSaysHowDampingEntersEachScheme) {
    const auto r = test::run_phasespace("schemes --explain");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_THAT(r.out, HasSubstr("how the damping term"));
    EXPECT_THAT(row(r.out.substr(r.out.find("how the damping term")), "yoshida4"),
                HasSubstr("e^(-h c/m)"));  // Yoshida's exact kick
    const auto help = test::run_phasespace("schemes --help");
    EXPECT_THAT(help.out, HasSubstr("T_num / T_exact - 1"));
    EXPECT_THAT(help.out, HasSubstr("grows linearly"));
}

}  // namespace
}  // namespace phasespace

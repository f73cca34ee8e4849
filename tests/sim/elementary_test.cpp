// sin, cos, exp of the force laws (sim/elementary.h) against libm over sweeps that include the
// arguments nearest to multiples of pi/2 and those past the fast range; the column forms equal
// the scalar ones bit for bit.

#include "sim/elementary.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace phasespace::sim {
namespace {

/// Units in the last place between a and b (0 for two NaNs).
std::int64_t ulps(double a, double b) {
    if (std::isnan(a) && std::isnan(b)) return 0;
    if (std::isnan(a) || std::isnan(b)) return std::numeric_limits<std::int64_t>::max();
    auto ordered = [](double x) {
        const auto i = std::bit_cast<std::int64_t>(x);
        return i < 0 ? std::numeric_limits<std::int64_t>::min() - i : i;
    };
    const std::int64_t d = ordered(a) - ordered(b);
    return d < 0 ? -d : d;
}

/// Random magnitudes 2^-30 .. 2^21 of both signs, the doubles around n pi/2 up to the fast
/// range, the values past it, and the special values.
std::vector<double> trig_sweep() {
    std::mt19937_64 rng(15);
    std::uniform_real_distribution<double> mantissa(-1, 1), exponent(-30, 21);
    std::vector<double> x;
    for (int i = 0; i < 100000; ++i)
        x.push_back(std::ldexp(mantissa(rng), static_cast<int>(exponent(rng))));
    std::uniform_int_distribution<std::int64_t> quadrant(1, 524287);
    for (int i = 0; i < 20000; ++i) {
        const double at = static_cast<double>(i < 100 ? i + 1 : quadrant(rng)) * 1.5707963267948966;
        x.push_back(at);
        x.push_back(std::nextafter(at, 0.0));
        x.push_back(-std::nextafter(at, 1e300));
    }
    for (double big : {823549.6, 823549.7, 1e6, 3e9, 1e22, 1e300})
        x.push_back(big), x.push_back(-big);
    x.push_back(std::numeric_limits<double>::infinity());
    x.push_back(std::numeric_limits<double>::quiet_NaN());
    x.push_back(0.0), x.push_back(-0.0), x.push_back(5e-324);
    return x;
}

TEST(Elementary, SinWithinTwoUlpsAndCosWithinOneUlpOfLibm) {
    std::int64_t worst_sin = 0, worst_cos = 0;
    for (double x : trig_sweep()) {
        worst_sin = std::max(worst_sin, ulps(law_sin(x), std::sin(x)));
        worst_cos = std::max(worst_cos, ulps(law_cos(x), std::cos(x)));
    }
    // sin's single polynomial on [-pi/2, pi/2] rounds up to 2 ulp near |r| = pi/2
    EXPECT_LE(worst_sin, 2);
    EXPECT_LE(worst_cos, 1);
    // the signed zero survives (sin(-0) = -0)
    EXPECT_TRUE(std::signbit(law_sin(-0.0)));
}

TEST(Elementary, ExpWithinOneUlpOfLibm) {
    std::mt19937_64 rng(16);
    std::uniform_real_distribution<double> wide(-760, 720), unit(-1, 1);
    std::int64_t worst = 0;
    for (int i = 0; i < 100000; ++i) {
        const double x = i % 2 == 0 ? wide(rng) : unit(rng);
        worst = std::max(worst, ulps(law_exp(x), std::exp(x)));
    }
    for (double x :
         {0.0, -0.0, 708.0, -708.0, 709.7, -745.0, 1e4, -1e4,
          std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::quiet_NaN()})
        worst = std::max(worst, ulps(law_exp(x), std::exp(x)));
    EXPECT_LE(worst, 1);
    EXPECT_EQ(law_exp(0.0), 1.0);
}

TEST(Elementary, PackedKernelsEqualTheScalarKernelsBitForBit) {
    // the fused preset steps take sin_kernel and exp_kernel on packs of eight springs: each
    // lane the double's bits, on the fast ranges (signed zeros included)
    std::vector<double> x = trig_sweep();
    x.push_back(0.0), x.push_back(-0.0);
    for (std::size_t first = 0; first + kPackLanes <= x.size(); first += kPackLanes) {
        Pack p, e;
        for (std::size_t j = 0; j < kPackLanes; ++j) {
            const double a = x[first + j];
            p[j] = std::fabs(a) <= kTrigFastMax ? a : 0.5;
            e[j] = std::fabs(a) <= kExpFastMax ? a : -0.5;
        }
        const Pack s = sin_kernel(p), y = exp_kernel(e);
        for (std::size_t j = 0; j < kPackLanes; ++j) {
            ASSERT_EQ(std::bit_cast<std::uint64_t>(s[j]),
                      std::bit_cast<std::uint64_t>(sin_kernel(double{p[j]})))
                << p[j];
            ASSERT_EQ(std::bit_cast<std::uint64_t>(y[j]),
                      std::bit_cast<std::uint64_t>(exp_kernel(double{e[j]})))
                << e[j];
        }
    }
}

TEST(Elementary, ColumnsEqualTheScalarFunctionsBitForBit) {
    const std::vector<double> all = trig_sweep();
    for (bool with_large : {false, true}) {
        std::vector<double> x;
        for (double a : all)
            if (with_large || std::fabs(a) <= 700) x.push_back(a);
        std::vector<double> s(x.size()), c(x.size()), e(x.size());
        for (std::size_t first = 0; first < x.size(); first += 256) {
            const std::size_t n = std::min<std::size_t>(256, x.size() - first);
            sin_columns(&x[first], &s[first], n);
            cos_columns(&x[first], &c[first], n);
            exp_columns(&x[first], &e[first], n);
        }
        for (std::size_t i = 0; i < x.size(); ++i) {
            ASSERT_EQ(ulps(s[i], law_sin(x[i])), 0) << x[i];
            ASSERT_EQ(ulps(c[i], law_cos(x[i])), 0) << x[i];
            ASSERT_EQ(ulps(e[i], law_exp(x[i])), 0) << x[i];
        }
    }
    // in place, as the evaluators call them
    std::vector<double> y = {0.5, 2e6, -3};
    sin_columns(y.data(), y.data(), y.size());
    EXPECT_EQ(y[0], law_sin(0.5));
    EXPECT_EQ(y[1], std::sin(2e6));
    EXPECT_EQ(y[2], law_sin(-3));
}

}  // namespace
}  // namespace phasespace::sim

#include <gtest/gtest.h>

#include <cmath>

#include "plot/figure.h"
#include "plot/ticks.h"

namespace phasespace {
namespace {

bool nice_step(double step) {
    const double mag = std::pow(10.0, std::floor(std::log10(step) + 1e-12));
    const double f = step / mag;
    return std::abs(f - 1) < 1e-9 || std::abs(f - 2) < 1e-9 || std::abs(f - 5) < 1e-9;
}

void expect_nice(double lo, double hi) {
    const plot::Ticks t = plot::nice_ticks(lo, hi);
    ASSERT_GE(t.values.size(), 2u) << lo << " " << hi;
    EXPECT_LE(t.values.size(), 12u) << lo << " " << hi;
    EXPECT_TRUE(nice_step(t.step)) << t.step;
    for (double v : t.values) {
        EXPECT_NEAR(std::remainder(v, t.step), 0, t.step * 1e-9) << v;
        if (std::isfinite(lo) && lo != hi) {
            EXPECT_GE(v, std::min(lo, hi) - t.step * 1e-9);
            EXPECT_LE(v, std::max(lo, hi) + t.step * 1e-9);
        }
    }
}

TEST(Ticks, NiceStepsForAwkwardRanges) {
    expect_nice(0, 1);
    expect_nice(-1.37, 2.91);
    expect_nice(1e-9, 3.3e-9);        // tiny
    expect_nice(2.5e7, 9.1e7);        // huge
    expect_nice(-850, -12);           // negative
    expect_nice(0.999999, 1.000001);  // narrow around a value
}

TEST(Ticks, KnownCases) {
    const plot::Ticks t = plot::nice_ticks(0, 1, 5);
    EXPECT_DOUBLE_EQ(t.step, 0.2);
    ASSERT_EQ(t.values.size(), 6u);
    EXPECT_NEAR(t.values[3], 0.6, 1e-15);
    const plot::Ticks u = plot::nice_ticks(-14.5, 14.5, 6);
    EXPECT_DOUBLE_EQ(u.step, 5);
    EXPECT_EQ(u.values.front(), -10);
    EXPECT_EQ(u.values.back(), 10);
    EXPECT_EQ(u.values[2], 0);  // exactly zero, no -1e-17
}

TEST(Ticks, SingleValueAndNonFiniteStillGiveARange) {
    const auto [lo, hi] = plot::nice_limits(3, 3);
    EXPECT_LT(lo, 3);
    EXPECT_GT(hi, 3);
    const auto [a, b] = plot::nice_limits(0, 0);
    EXPECT_LT(a, 0);
    EXPECT_GT(b, 0);
    const auto [c, d] = plot::nice_limits(NAN, 1);
    EXPECT_EQ(c, -1);
    EXPECT_EQ(d, 1);
    EXPECT_GE(plot::nice_ticks(5, 5).values.size(), 2u);
}

TEST(Ticks, LimitsEndOnTicks) {
    // span 4.28 / 5 intervals = 0.856 -> step 1
    const auto [lo, hi] = plot::nice_limits(-1.37, 2.91);
    EXPECT_DOUBLE_EQ(lo, -2.0);
    EXPECT_DOUBLE_EQ(hi, 3.0);
    // span 0.7 / 5 = 0.14 -> step 0.1
    const auto [a, b] = plot::nice_limits(0.23, 0.93);
    EXPECT_NEAR(a, 0.2, 1e-15);
    EXPECT_NEAR(b, 1.0, 1e-15);
}

TEST(Ticks, Labels) {
    EXPECT_EQ(plot::tick_label(0.25, 0.05), "0.25");
    EXPECT_EQ(plot::tick_label(0.2, 0.2), "0.2");
    EXPECT_EQ(plot::tick_label(-1, 0.5), "\u22121.0");
    EXPECT_EQ(plot::tick_label(1500, 500), "1500");
    EXPECT_EQ(plot::tick_label(0, 0.1), "0");
    EXPECT_EQ(plot::tick_label(2e-5, 1e-5), "2\u00d710^{\u22125}");
    EXPECT_EQ(plot::tick_label(1e6, 1e6), "10^{6}");
    EXPECT_EQ(plot::log_tick_label(1e-3), "10^{\u22123}");
    EXPECT_EQ(plot::log_tick_label(1), "1");
}

TEST(Ticks, LogDecades) {
    const plot::Ticks t = plot::log_ticks(2e-4, 5e3);
    ASSERT_FALSE(t.values.empty());
    EXPECT_NEAR(t.values.front(), 1e-3, 1e-18);
    EXPECT_NEAR(t.values.back(), 1e3, 1e-9);
    EXPECT_LE(t.values.size(), 8u);
    EXPECT_TRUE(plot::log_ticks(-1, 10).values.empty());
}

TEST(Layout, GridShapes) {
    EXPECT_EQ(plot::grid_shape(1, 0, 0), (std::pair{1, 1}));
    EXPECT_EQ(plot::grid_shape(3, 0, 0), (std::pair{1, 3}));
    EXPECT_EQ(plot::grid_shape(5, 0, 0), (std::pair{2, 3}));
    EXPECT_EQ(plot::grid_shape(5, 1, 0), (std::pair{1, 5}));
    EXPECT_EQ(plot::grid_shape(6, 0, 2), (std::pair{3, 2}));
}

}  // namespace
}  // namespace phasespace

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "sim/registry.h"
#include "sim/schemes/butcher.h"
#include "test_util.h"

namespace phasespace {
namespace {

TEST(Butcher, HandWrittenHeunAndRk4AgreeWithTheirTableauxWithinFourUlp) {
    const auto heun_tab = sim::find_scheme("tableau:1:1/2,1/2");
    const auto rk4_tab = sim::find_scheme("tableau:1/2;0,1/2;0,0,1:1/6,1/3,1/3,1/6");
    const double states[][2] = {{1, 0}, {0, 1}, {-0.3, 2.2}, {5, -7}};
    for (const auto& [q0, v0] : states) {
        for (double c : {0.0, 0.7}) {
            for (auto [hand, tab] : {std::pair{sim::find_scheme("heun"), heun_tab},
                                     std::pair{sim::find_scheme("rk4"), rk4_tab}}) {
                const auto [qa, va] = test::step_single(*hand, 1.3, 40, c, q0, v0, 0.03, 1);
                const auto [qb, vb] = test::step_single(*tab, 1.3, 40, c, q0, v0, 0.03, 1);
                EXPECT_TRUE(test::within_ulps(qa, qb, 4, 0))
                    << hand->info().name << " " << qa << " " << qb;
                EXPECT_TRUE(test::within_ulps(va, vb, 4, 0))
                    << hand->info().name << " " << va << " " << vb;
            }
        }
    }
}

TEST(Butcher, OrderConditions) {
    auto order = [](const char* spec) {
        return sim::butcher_order(sim::parse_butcher_tableau(spec));
    };
    EXPECT_EQ(order(":1"), 1);                                 // forward Euler
    EXPECT_EQ(order("1/2:0,1"), 2);                            // midpoint
    EXPECT_EQ(order("1/2;-1,2:1/6,2/3,1/6"), 3);               // Kutta
    EXPECT_EQ(order("1/2;0,1/2;0,0,1:1/6,1/3,1/3,1/6"), 4);    // RK4
    EXPECT_EQ(order("1/3;-1/3,1;1,-1,1:1/8,3/8,3/8,1/8"), 4);  // 3/8 rule
    EXPECT_EQ(order("1/2;0,1/2;0,0,1:1/6,1/3,1/3,1/5"), 0);    // weights do not sum to 1
    // sum b c = 1/2 holds, sum b c^2 = 3/8 != 1/3
    EXPECT_EQ(order("1/2;0,1/2;0,0,1:1/4,1/4,1/4,1/4"), 2);
    EXPECT_EQ(order("1/2;0,1/2;0,0,1:0,0,0,1"), 1);  // sum b c = 1
}

TEST(Butcher, TableauSchemesReportTheirFacts) {
    const auto s = sim::find_scheme("tableau:1/2;-1,2:1/6,2/3,1/6");
    EXPECT_EQ(s->info().order, 3);
    EXPECT_EQ(s->info().stages, 3);
    EXPECT_EQ(s->info().force_evaluations, 3);
    EXPECT_FALSE(s->info().implicit);
    // the same as the hand-written Kutta RK3 up to rounding
    const auto [qa, va] = test::step_single(*s, 1, 100, 0, 1, 0, 0.01, 100);
    const auto [qb, vb] = test::step_single(*sim::find_scheme("rk3"), 1, 100, 0, 1, 0, 0.01, 100);
    EXPECT_NEAR(qa, qb, 1e-13);
    EXPECT_NEAR(va, vb, 1e-12);
}

TEST(Butcher, MalformedTableauxAreRejectedWithAReason) {
    using ::testing::HasSubstr;
    auto msg = [](const char* name) {
        try {
            sim::find_scheme(name);
        } catch (const InvalidInput& e) {
            return std::string(e.what());
        }
        return std::string("(accepted)");
    };
    EXPECT_THAT(msg("tableau:1/2,1:1/2,1/2"), HasSubstr("row 1 of A needs 1 entries"));
    EXPECT_THAT(msg("tableau:1:1/2,1/2,0"), HasSubstr("need 2 rows of A"));
    EXPECT_THAT(msg("tableau:x:1/2,1/2"), HasSubstr("'x' is not a number"));
    EXPECT_THAT(msg("tableau:1:1/0,1/2"), HasSubstr("'1/0'"));
    EXPECT_THAT(msg("tableau:1:1/3,1/3"), HasSubstr("must sum to 1"));
    EXPECT_THAT(msg("runge"), HasSubstr("unknown scheme 'runge' (known: forward-euler, heun"));
}

TEST(Registry, ListsParseAndRejectDuplicates) {
    EXPECT_EQ(sim::parse_scheme_list("all").size(), sim::builtin_schemes().size());
    EXPECT_EQ(sim::parse_scheme_list("lecture").size(), 5u);
    const auto two = sim::parse_scheme_list("rk4,heun");
    ASSERT_EQ(two.size(), 2u);
    EXPECT_EQ(two[1]->info().name, "heun");
    const auto with_tab = sim::parse_scheme_list("heun,tableau:1/2;0,1/2;0,0,1:1/6,1/3,1/3,1/6");
    ASSERT_EQ(with_tab.size(), 2u);
    EXPECT_EQ(with_tab[1]->info().order, 4);
    EXPECT_THROW(sim::parse_scheme_list("rk4,rk4"), InvalidInput);
    EXPECT_THROW(sim::parse_scheme_list("rk4,,heun"), InvalidInput);
}

TEST(Registry, NamesAreKebabCaseAndFactsAreConsistent) {
    for (const auto& s : sim::builtin_schemes()) {
        const auto& i = s->info();
        for (char ch : i.name)
            EXPECT_TRUE(std::islower(ch) || std::isdigit(ch) || ch == '-') << i.name;
        EXPECT_GE(i.order, 1);
        EXPECT_GE(i.force_evaluations, 1);
        EXPECT_FALSE(i.title.empty());
    }
}

}  // namespace
}  // namespace phasespace

// How schemes look in figures: registry facts, not names spelled out in the figure code.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "figure/schemes.h"
#include "sim/registry.h"

namespace phasespace {
namespace {

unsigned rgb(plot::Color c) {
    auto ch = [](float v) { return static_cast<unsigned>(v * 255.0f + 0.5f); };
    return ch(c.r) << 16 | ch(c.g) << 8 | ch(c.b);
}

TEST(SchemeLook, EveryBuiltinSchemeKeepsItsFixedColour) {
    // the light palette: Okabe-Ito then Tol, darkened to a contrast of 4.5 on white
    const std::pair<const char*, unsigned> expected[] = {
        {"forward-euler", 0xC05500},
        {"heun", 0x9C6C00},
        {"rk4", 0x008561},
        {"backward-euler", 0x0072B2},
        {"symplectic-euler", 0xA26085},
        {"symplectic-euler-q", 0x3B7BA0},
        {"velocity-verlet", 0x332288},
        {"implicit-midpoint", 0x882255},
        {"midpoint", 0x348174},
        {"ralston", 0x787828},
        {"rk3", 0x117733},
        {"yoshida4", 0xAA4499},
        {"rk38", 0x5078A1},
    };
    for (const auto& [name, colour] : expected) {
        EXPECT_EQ(rgb(figure::scheme_color(name)), colour) << name;
        EXPECT_EQ(figure::scheme_color(name).a, 1.0f) << name;
    }
    EXPECT_EQ(std::size(expected), sim::builtin_schemes().size());
}

TEST(SchemeLook, BuiltinSchemesHaveDistinctColourSlots) {
    std::set<int> slots;
    for (const sim::SchemePtr& s : sim::builtin_schemes()) {
        EXPECT_GE(s->info().color_slot, 0) << s->info().name;
        EXPECT_TRUE(slots.insert(s->info().color_slot).second) << s->info().name;
    }
}

TEST(SchemeLook, SchemesWithoutASlotAreGrey) {
    EXPECT_EQ(rgb(figure::scheme_color("tableau::1")), 0x767676u);
    EXPECT_EQ(rgb(figure::scheme_color("no-such-scheme")), 0x767676u);
    EXPECT_EQ(rgb(plot::palette_color(-1)), 0x767676u);
    EXPECT_EQ(rgb(plot::palette_color(1000)), 0x767676u);
}

TEST(SchemeLook, TitlesComeFromTheRegistryAndUnknownNamesStayAsGiven) {
    EXPECT_EQ(figure::scheme_title("heun"), "Heun (RK2)");
    EXPECT_EQ(figure::scheme_title("no-such-scheme"), "no-such-scheme");
}

TEST(SchemeLook, OnlySymplecticEulerVariantsCarryAModifiedEnergy) {
    for (const sim::SchemePtr& s : sim::builtin_schemes()) {
        const sim::ModifiedEnergy form = s->info().modified_energy;
        if (s->info().name == "symplectic-euler")
            EXPECT_EQ(form, sim::ModifiedEnergy::minus_qv);
        else if (s->info().name == "symplectic-euler-q")
            EXPECT_EQ(form, sim::ModifiedEnergy::plus_qv);
        else
            EXPECT_EQ(form, sim::ModifiedEnergy::none) << s->info().name;
    }
}

}  // namespace
}  // namespace phasespace

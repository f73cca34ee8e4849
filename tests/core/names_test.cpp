#include "core/names.h"

#include <gtest/gtest.h>

#include <string>

#include "core/error.h"

namespace phasespace {
namespace {

enum class Colour { red, green, light_blue, unnamed };

constexpr auto kColourNames = name_table<Colour>({
    {Colour::red, "red"},
    {Colour::green, "green"},
    {Colour::light_blue, "light-blue"},
});

static_assert(kColourNames.size() == 3);
static_assert(kColourNames.name_of(Colour::light_blue) == "light-blue");
static_assert(kColourNames.find("green") == Colour::green);

TEST(NameTable, NameOfGivesEachValuesNameAndQuestionMarkForAValueNotInTheTable) {
    EXPECT_EQ(kColourNames.name_of(Colour::red), "red");
    EXPECT_EQ(kColourNames.name_of(Colour::green), "green");
    EXPECT_EQ(kColourNames.name_of(Colour::light_blue), "light-blue");
    EXPECT_EQ(kColourNames.name_of(Colour::unnamed), "?");
}

TEST(NameTable, ParseIsTheInverseOfNameOfForEveryEntry) {
    for (const Named<Colour>& e : kColourNames) {
        EXPECT_EQ(kColourNames.parse(e.name), e.value) << e.name;
    }
}

TEST(NameTable, FindMatchesWholeNamesExactly) {
    EXPECT_EQ(kColourNames.find("red"), Colour::red);
    EXPECT_FALSE(kColourNames.find("Red"));
    EXPECT_FALSE(kColourNames.find("re"));
    EXPECT_FALSE(kColourNames.find("red "));
    EXPECT_FALSE(kColourNames.find(""));
    EXPECT_FALSE(kColourNames.find("light_blue"));
}

TEST(NameTable, ParseOfAnUnknownNameThrowsInvalidInputListingTheAllowedNames) {
    try {
        (void)kColourNames.parse("blue");
        FAIL() << "parse accepted \"blue\"";
    } catch (const InvalidInput& e) {
        EXPECT_STREQ(e.what(),
                     "expected one of \"red\", \"green\" or \"light-blue\", got \"blue\"");
    }
}

TEST(NameTable, QuotedListJoinsWithCommasAndOrBeforeTheLast) {
    EXPECT_EQ(kColourNames.quoted_list(), "\"red\", \"green\" or \"light-blue\"");
    EXPECT_EQ(name_table<Colour>({{Colour::red, "red"}}).quoted_list(), "\"red\"");
    EXPECT_EQ(name_table<Colour>({{Colour::red, "red"}, {Colour::green, "green"}}).quoted_list(),
              "\"red\" or \"green\"");
}

TEST(NameTable, BarListJoinsTheNamesInTableOrderForHelpTexts) {
    EXPECT_EQ(kColourNames.bar_list(), "red|green|light-blue");
    EXPECT_EQ(name_table<Colour>({{Colour::green, "green"}}).bar_list(), "green");
}

}  // namespace
}  // namespace phasespace

// Every theme's palette, text and frame against what it is seen on, by the WCAG 2 contrast
// ratio implemented in wcag.h from its definition (WCAG 2.x, "relative luminance" and "contrast
// ratio"), not from plot's code.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "plot/theme.h"
#include "wcag.h"

namespace phasespace {
namespace {

using test::contrast;
using test::luminance;
using test::over;

/// What a theme's lines and text can be drawn on: the figure background, the panel, a legend or
/// note box, each over the slide the theme is meant for (opaque themes: their background).
std::vector<std::pair<std::string, plot::Color>> grounds(const plot::Theme& t) {
    const plot::Color slide = over(t.background, t.slide);
    const plot::Color panel = over(t.panel, slide);
    return {{"background", slide}, {"panel", panel}, {"legend box", over(t.legend_fill, panel)}};
}

TEST(Wcag, TheFormulaGivesTheKnownRatios) {
    EXPECT_NEAR(contrast({0, 0, 0, 1}, {1, 1, 1, 1}), 21.0, 1e-12);
    EXPECT_NEAR(contrast({1, 1, 1, 1}, {1, 1, 1, 1}), 1.0, 1e-12);
    // #767676 on white is the well-known 4.54:1; #777777 just misses 4.5 (4.48)
    EXPECT_NEAR(contrast({118 / 255.0f, 118 / 255.0f, 118 / 255.0f, 1}, {1, 1, 1, 1}), 4.54, 0.005);
    EXPECT_NEAR(contrast({119 / 255.0f, 119 / 255.0f, 119 / 255.0f, 1}, {1, 1, 1, 1}), 4.48, 0.005);
}

TEST(Themes, EveryPaletteSlotAndTextColourHasContrastOnWhatItIsDrawnOn) {
    for (const std::string_view name : plot::kThemes) {
        const plot::Theme t = plot::make_theme(name);
        for (const auto& [where, ground] : grounds(t)) {
            const std::string at = std::string(name) + ", on the " + where;
            // text: WCAG AA for normal text, 4.5
            EXPECT_GE(contrast(t.text, ground), 4.5) << at << ": text";
            EXPECT_GE(contrast(t.muted, ground), 4.5) << at << ": muted (tick labels, subtitles)";
            // lines: 3 (WCAG 2.1 non-text contrast); the palette also colours notes (a run that
            // diverged, an orbit off the window), so it is held to 4.5 as well
            EXPECT_GE(contrast(t.frame, ground), 3.0) << at << ": frame";
            for (int slot = 0; slot < static_cast<int>(t.palette.size()); ++slot) {
                const plot::Color c = plot::palette_color(t, slot);
                EXPECT_GE(contrast(c, ground), 3.0) << at << ": palette slot " << slot;
                EXPECT_GE(contrast(c, ground), 4.5)
                    << at << ": palette slot " << slot << " as text";
            }
            EXPECT_GE(contrast(plot::palette_color(t, -1), ground), 4.5) << at << ": no slot";
        }
    }
}

TEST(Themes, TransparentThemesAreTransparentAndMadeForTheirSlides) {
    const plot::Theme light = plot::make_theme("transparent-light");
    const plot::Theme dark = plot::make_theme("transparent-dark");
    EXPECT_EQ(light.background.a, 0);
    EXPECT_EQ(dark.background.a, 0);
    EXPECT_EQ(light.panel.a, 0);
    // dark text for a white slide, light text for a dark one
    EXPECT_LT(luminance(light.text), 0.05);
    EXPECT_GT(luminance(dark.text), 0.8);
    EXPECT_EQ(luminance(light.slide), 1.0);
    // the darker the slide, the better light colours read: #303030 is the lightest checked
    EXPECT_NEAR(luminance(dark.slide), luminance({48 / 255.0f, 48 / 255.0f, 48 / 255.0f, 1}),
                1e-12);
    // "transparent", the old name, is transparent-light
    const plot::Theme alias = plot::make_theme("transparent");
    EXPECT_EQ(alias.text.r, light.text.r);
    EXPECT_EQ(alias.background.a, 0);
    EXPECT_THROW(plot::make_theme("sepia"), InvalidInput);
}

}  // namespace
}  // namespace phasespace

// A project linking the installed phasespace: MatchesGolden passes on an equal image, fails on a
// changed one (writing its actual and diff images), and compare_images gives the counts.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>

#include "golden/gtest_matcher.h"
#include "io/png.h"

namespace {

namespace fs = std::filesystem;
using phasespace::io::Image;
using phasespace::io::Rgba8;

const fs::path kBaseline = fs::path(CONSUMER_SOURCE_DIR) / "baselines" / "gradient.png";

/// The image baselines/gradient.png holds: 24x16, red 10 x, green 15 y, blue 128.
Image gradient() {
    Image image(24, 16);
    for (int y = 0; y < 16; ++y) {
        for (int x = 0; x < 24; ++x) {
            image.set(x, y, {std::uint8_t(10 * x), std::uint8_t(15 * y), 128, 255});
        }
    }
    return image;
}

phasespace::GoldenOptions options() {
    phasespace::GoldenOptions o;
    o.output_dir = "consumer-output";
    return o;
}

TEST(Consumer, TheGradientMatchesItsGoldenImage) {
    EXPECT_THAT(gradient(), phasespace::MatchesGolden(kBaseline, options()));
}

TEST(Consumer, AChangedGradientFailsAndKeepsItsActualAndDiffImages) {
    Image changed = gradient();
    changed.set(3, 3, {0, 0, 0, 255});
    changed.set(20, 12, {255, 255, 255, 255});
    ::testing::StringMatchResultListener why;
    EXPECT_FALSE(::testing::ExplainMatchResult(phasespace::MatchesGolden(kBaseline, options()),
                                               changed, &why));
    EXPECT_THAT(why.str(), ::testing::HasSubstr("2 differing pixels of 384"));
    EXPECT_EQ(phasespace::io::read_png("consumer-output/gradient.actual.png"), changed);
    const Image diff = phasespace::io::read_png("consumer-output/gradient.diff.png");
    EXPECT_EQ(diff.get(3, 3), (Rgba8{255, 0, 0, 255}));
    EXPECT_EQ(diff.get(20, 12), (Rgba8{255, 0, 0, 255}));
    // two pixels allowed: it matches, and the kept images are gone
    phasespace::GoldenOptions lenient = options();
    lenient.max_diff_pixels = 2;
    EXPECT_THAT(changed, phasespace::MatchesGolden(kBaseline, lenient));
    EXPECT_FALSE(fs::exists("consumer-output/gradient.actual.png"));
}

TEST(Consumer, MatchesGoldenTakesTheExpectedImageItself) {
    phasespace::GoldenOptions o = options();
    o.name = "in-memory";
    EXPECT_THAT(gradient(), phasespace::MatchesGolden(gradient(), o));
    Image changed = gradient();
    changed.set(7, 2, {0, 0, 0, 255});
    ::testing::StringMatchResultListener why;
    EXPECT_FALSE(
        ::testing::ExplainMatchResult(phasespace::MatchesGolden(gradient(), o), changed, &why));
    EXPECT_THAT(why.str(), ::testing::HasSubstr("1 differing pixels of 384"));
    EXPECT_EQ(phasespace::io::read_png("consumer-output/in-memory.actual.png"), changed);
    EXPECT_EQ(phasespace::io::read_png("consumer-output/in-memory.diff.png").get(7, 2),
              (Rgba8{255, 0, 0, 255}));
    // a size mismatch fails (the in-memory image is the baseline)
    EXPECT_FALSE(::testing::Value(Image(24, 15), phasespace::MatchesGolden(gradient(), o)));
}

TEST(Consumer, CompareImagesCountsWhatComparePrints) {
    Image changed = gradient();
    changed.set(5, 5, {0, 0, 0, 255});
    const phasespace::compare::CompareResult r =
        phasespace::compare_images(gradient(), changed, options());
    EXPECT_EQ(r.diff_pixels, 1);
    EXPECT_EQ(r.compared_pixels, 384);
    EXPECT_FALSE(r.pass);
    EXPECT_TRUE(phasespace::compare_images(gradient(), gradient()).identical);
}

}  // namespace

#include "compare/pixel_diff.h"

#include <gtest/gtest.h>

#include <cmath>

namespace phasespace::compare {
namespace {

using io::Image;
using io::Rgba8;

/// Kotsarenko & Ramos' YIQ weights as pixelmatch uses them: squared distance of a pure red
/// change dr is dr^2 (0.5053 Y_r^2 + 0.299 I_r^2 + 0.1957 Q_r^2).
constexpr double red_weight = 0.5053 * 0.29889531 * 0.29889531 + 0.299 * 0.59597799 * 0.59597799 +
                              0.1957 * 0.21147017 * 0.21147017;

/// The differing-pixel count of a classification.
long long count(const std::vector<PixelClass>& classes, bool antialiased = false) {
    long long n = 0;
    for (PixelClass c : classes) n += antialiased ? c == PixelClass::antialiased : is_different(c);
    return n;
}

/// A 30x12 grey image with a 6-px black vertical line (x = 10..15 + shift) whose edges are
/// anti-aliased by one column of grey 128 on each side, on white.
Image aa_line(int shift) {
    Image image(30, 12);
    for (int y = 0; y < 12; ++y) {
        for (int x = 0; x < 30; ++x) {
            const int c = x - shift;
            const std::uint8_t v = (c >= 10 && c <= 15) ? 0 : (c == 9 || c == 16) ? 128 : 255;
            image.set(x, y, {v, v, v, 255});
        }
    }
    return image;
}

TEST(CompareYiq, RedChangeDeltaIsTheHandComputedWeightTimesTheSquare) {
    const Rgba8 a{200, 100, 50, 255}, b{247, 100, 50, 255};
    // dr = -47: Y = -47 * 0.29889531 < 0 (actual brighter) -> positive delta.
    EXPECT_NEAR(yiq_delta(&a.r, &b.r, 0, AlphaBackground::white), 47.0 * 47.0 * red_weight, 1e-9);
    EXPECT_NEAR(yiq_delta(&b.r, &a.r, 0, AlphaBackground::white), -47.0 * 47.0 * red_weight, 1e-9);
    EXPECT_EQ(yiq_delta(&a.r, &a.r, 0, AlphaBackground::white), 0.0);
}

TEST(CompareYiq, GreyChangeIsPureLuma) {
    // dr = dg = db = d: I and Q vanish, Y = d (the weights sum to 1.00000001).
    const Rgba8 a{100, 100, 100, 255}, b{90, 90, 90, 255};
    const double y = 10 * 0.29889531 + 10 * 0.58662247 + 10 * 0.11448223;
    EXPECT_NEAR(yiq_delta(&a.r, &b.r, 0, AlphaBackground::white), -0.5053 * y * y, 1e-6);
}

TEST(CompareYiq, AlphaIsBlendedAgainstWhiteOrPixelmatchsCheckerboard) {
    const Rgba8 a{100, 150, 200, 255}, b{100, 150, 200, 155};
    const auto expected_delta = [&](double rb, double gb, double bb) {
        const double da = 100;
        const double dr = (100 * 255 - 100 * 155 - rb * da) / 255;
        const double dg = (150 * 255 - 150 * 155 - gb * da) / 255;
        const double db = (200 * 255 - 200 * 155 - bb * da) / 255;
        const double y = dr * 0.29889531 + dg * 0.58662247 + db * 0.11448223;
        const double i = dr * 0.59597799 - dg * 0.27417610 - db * 0.32180189;
        const double q = dr * 0.21147017 - dg * 0.52261711 + db * 0.31114694;
        const double d = 0.5053 * y * y + 0.299 * i * i + 0.1957 * q * q;
        return y > 0 ? -d : d;
    };
    EXPECT_DOUBLE_EQ(yiq_delta(&a.r, &b.r, 0, AlphaBackground::white),
                     expected_delta(255, 255, 255));
    // Byte offset 8: 8 / 1.618... = 4.94 -> 4 (even), 8 / 2.618... = 3.06 -> 3 (odd).
    EXPECT_DOUBLE_EQ(yiq_delta(&a.r, &b.r, 8, AlphaBackground::checkerboard),
                     expected_delta(48, 48, 207));
}

TEST(CompareYiq, FullyTransparentPixelsOfAnyColourAreSimilar) {
    const Rgba8 a{255, 0, 0, 0}, b{0, 0, 255, 0};
    EXPECT_EQ(yiq_delta(&a.r, &b.r, 4, AlphaBackground::checkerboard), 0.0);
}

TEST(ComparePixelClasses, IdenticalImagesHaveOnlySamePixels) {
    const Image a = aa_line(0);
    const auto classes = classify_pixels(a, a, {}, {});
    for (PixelClass c : classes) ASSERT_EQ(c, PixelClass::same);
}

TEST(ComparePixelClasses, OnePixelRedChangeDiffersExactlyAboveTheThreshold) {
    // threshold 0.1: max delta 35215 * 0.01 = 352.15; dr = 46 gives 338.76, dr = 47 353.65.
    ASSERT_LT(46 * 46 * red_weight, 352.15);
    ASSERT_GT(47 * 47 * red_weight, 352.15);
    for (const int dr : {46, 47}) {
        Image a(9, 7, {100, 100, 100, 255}), b = a;
        b.set(4, 3, {std::uint8_t(100 + dr), 100, 100, 255});
        const auto classes = classify_pixels(a, b, {}, {});
        EXPECT_EQ(count(classes), dr == 47 ? 1 : 0) << "dr = " << dr;
        EXPECT_EQ(classes[3 * 9 + 4], dr == 47 ? PixelClass::different : PixelClass::similar);
    }
}

TEST(ComparePixelClasses, DarkerActualPixelIsTheAlternativeClass) {
    Image a(5, 5, {200, 200, 200, 255}), b = a;
    b.set(2, 2, {20, 20, 20, 255});
    EXPECT_EQ(classify_pixels(a, b, {}, {})[12], PixelClass::different_darker);
    EXPECT_EQ(classify_pixels(b, a, {}, {})[12], PixelClass::different);
}

TEST(ComparePixelClasses, ShiftedAntialiasedLineIsAntialiasingUnlessIncluded) {
    // The 1-px shift changes the 4 edge columns (grey <-> black, white <-> grey) of all 12 rows;
    // each changed pixel sits between solid dark and solid bright areas: 48 anti-aliased pixels.
    const Image a = aa_line(0), b = aa_line(1);
    const auto classes = classify_pixels(a, b, {}, {});
    EXPECT_EQ(count(classes), 0);
    EXPECT_EQ(count(classes, true), 48);
    for (const int x : {9, 10, 16, 17}) EXPECT_EQ(classes[5 * 30 + x], PixelClass::antialiased);
    PixelDiffParams include;
    include.include_aa = true;
    const auto included = classify_pixels(a, b, {}, include);
    EXPECT_EQ(count(included), 48);
    EXPECT_EQ(count(included, true), 0);
}

TEST(ComparePixelClasses, HardOnePixelShiftIsNotAntialiasing) {
    // A 1-px black line with no grey fringe moved by one column: 2 columns x 8 rows differ.
    Image a(12, 8, {255, 255, 255, 255}), b = a;
    for (int y = 0; y < 8; ++y) a.set(5, y, {0, 0, 0, 255}), b.set(6, y, {0, 0, 0, 255});
    const auto classes = classify_pixels(a, b, {}, {});
    EXPECT_EQ(count(classes), 16);
    EXPECT_EQ(count(classes, true), 0);
}

TEST(ComparePixelClasses, AlphaOnlyChangeDiffers) {
    // Dark grey 20 losing 100 of its alpha: delta 4291 over white, 1438 over the checkerboard
    // colour (48, 207, 48) of this pixel's byte offset 100; both above 352.15.
    Image a(6, 6, {20, 20, 20, 255}), b = a;
    b.set(1, 4, {20, 20, 20, 155});
    for (const auto background : {AlphaBackground::white, AlphaBackground::checkerboard}) {
        PixelDiffParams p;
        p.background = background;
        EXPECT_EQ(count(classify_pixels(a, b, {}, p)), 1);
    }
    b.set(1, 4, {20, 20, 20, 250});  // da = 5 over white: Y = -4.61, delta 10.7 < 352.15
    PixelDiffParams white;
    white.background = AlphaBackground::white;
    EXPECT_EQ(count(classify_pixels(a, b, {}, white)), 0);
}

TEST(ComparePixelClasses, IgnoredPixelsAreNeverCompared) {
    Image a(4, 4, {0, 0, 0, 255}), b(4, 4, {255, 255, 255, 255});
    std::vector<std::uint8_t> ignore(16, 0);
    ignore[5] = ignore[6] = 1;
    const auto classes = classify_pixels(a, b, ignore, {});
    EXPECT_EQ(count(classes), 14);
    EXPECT_EQ(classes[5], PixelClass::ignored);
    EXPECT_EQ(classes[6], PixelClass::ignored);
}

}  // namespace
}  // namespace phasespace::compare

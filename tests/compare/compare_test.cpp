#include "compare/compare.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "compare/diff_image.h"
#include "compare/metrics.h"
#include "compare/pixel_diff.h"

namespace phasespace::compare {
namespace {

using io::Image;
using io::Rgba8;
using ::testing::HasSubstr;

const Rgba8 grey{100, 150, 200, 255};
const Rgba8 black{0, 0, 0, 255};

/// A 10x8 grey image and a copy with black pixels at (2, 2) and (7, 5).
std::pair<Image, Image> two_spots() {
    Image a(10, 8, grey), b = a;
    b.set(2, 2, black);
    b.set(7, 5, black);
    return {a, b};
}

TEST(CompareImages, IdenticalImagesTakeTheFastPath) {
    const Image a(10, 8, grey);
    const CompareResult r = compare_images(a, a, {});
    EXPECT_TRUE(r.identical);
    EXPECT_TRUE(r.pass);
    EXPECT_EQ(r.diff_pixels, 0);
    EXPECT_EQ(r.aa_pixels, 0);
    EXPECT_EQ(r.compared_pixels, 80);
    EXPECT_EQ(r.rms, 0.0);
    EXPECT_EQ(r.ssim, 1.0);
    EXPECT_TRUE(std::isinf(r.psnr));
}

TEST(CompareImages, AnyDifferingPixelFailsByDefault) {
    const auto [a, b] = two_spots();
    const CompareResult r = compare_images(a, b, {});
    EXPECT_FALSE(r.identical);
    EXPECT_EQ(r.diff_pixels, 2);
    EXPECT_DOUBLE_EQ(r.diff_ratio, 2.0 / 80.0);
    EXPECT_EQ(r.clusters.count, 2);
    EXPECT_FALSE(r.pass);
    ASSERT_EQ(r.failures.size(), 1u);
    EXPECT_THAT(r.failures[0], HasSubstr("2 differing pixels"));
}

TEST(CompareImages, ToleranceBoundsDecideTheVerdict) {
    const auto [a, b] = two_spots();
    CompareParams p;
    p.max_diff_pixels = 2;
    EXPECT_TRUE(compare_images(a, b, p).pass);
    p.max_diff_pixels = 1;
    EXPECT_FALSE(compare_images(a, b, p).pass);
    p.max_diff_pixels.reset();
    p.max_diff_ratio = 0.025;  // exactly 2 / 80
    EXPECT_TRUE(compare_images(a, b, p).pass);
    p.max_diff_ratio = 0.02;
    EXPECT_FALSE(compare_images(a, b, p).pass);
}

TEST(CompareImages, IgnoreRectanglesAndMaskLeaveSpotsOut) {
    const auto [a, b] = two_spots();
    CompareParams p;
    p.ignore.push_back({0, 0, 4, 4});    // covers (2, 2): 16 pixels
    p.ignore.push_back({8, 6, 10, 10});  // clipped to 2x2 = 4 pixels
    CompareResult r = compare_images(a, b, p);
    EXPECT_EQ(r.diff_pixels, 1);
    EXPECT_EQ(r.ignored_pixels, 20);
    EXPECT_EQ(r.compared_pixels, 60);
    Image mask(10, 8, {0, 0, 0, 255});
    mask.set(7, 5, {255, 255, 255, 255});
    mask.set(0, 0, {255, 255, 255, 0});  // transparent: not ignored
    p.mask = mask;
    r = compare_images(a, b, p);
    EXPECT_EQ(r.diff_pixels, 0);
    EXPECT_EQ(r.ignored_pixels, 21);
    EXPECT_TRUE(r.pass);
}

TEST(CompareImages, MaskOfAnotherSizeIsASizeMismatch) {
    const auto [a, b] = two_spots();
    CompareParams p;
    p.mask = Image(9, 8);
    try {
        compare_images(a, b, p);
        FAIL() << "no SizeMismatch";
    } catch (const SizeMismatch& e) {
        EXPECT_EQ(e.exit_code(), 6);
        EXPECT_THAT(e.what(), HasSubstr("9x8"));
        EXPECT_THAT(e.what(), HasSubstr("10x8"));
    }
}

TEST(CompareImages, SizeMismatchFailsByDefaultNamingBothSizes) {
    const Image a(10, 8, grey), b(12, 7, grey);
    try {
        compare_images(a, b, {});
        FAIL() << "no SizeMismatch";
    } catch (const SizeMismatch& e) {
        EXPECT_EQ(e.exit_code(), exit_code::size_mismatch);
        EXPECT_THAT(e.what(), HasSubstr("expected 10x8, actual 12x7"));
    }
}

TEST(CompareImages, CropComparesTheCommonAreaWithANote) {
    const Image a(10, 8, grey), b(12, 7, grey);
    CompareParams p;
    p.size_policy = SizePolicy::crop;
    const CompareResult r = compare_images(a, b, p);
    EXPECT_EQ(r.width, 10);
    EXPECT_EQ(r.height, 7);
    EXPECT_TRUE(r.identical);
    EXPECT_TRUE(r.pass);
    ASSERT_EQ(r.notes.size(), 1u);
    EXPECT_THAT(r.notes[0], HasSubstr("common 10x7"));
}

TEST(CompareImages, PadMakesTheMissingAreaTransparentAndDifferent) {
    // Padded to 12x8: the expected image lacks columns 10-11 (16 px), the actual row 7 (12 px).
    const Image a(10, 8, grey), b(12, 7, grey);
    CompareParams p;
    p.size_policy = SizePolicy::pad;
    const CompareResult r = compare_images(a, b, p);
    EXPECT_EQ(r.width, 12);
    EXPECT_EQ(r.height, 8);
    EXPECT_EQ(r.diff_pixels,
              2 * 7 + 10 * 1);  // (10..11, 0..6) and (0..9, 7); (10..11, 7) both empty
    EXPECT_FALSE(r.pass);
    ASSERT_EQ(r.notes.size(), 1u);
    EXPECT_THAT(r.notes[0], HasSubstr("padded both to 12x8"));
}

TEST(CompareImages, AntialiasedPixelsAreBoundedSeparately) {
    Image a(30, 12, {255, 255, 255, 255}), b = a;
    for (int y = 0; y < 12; ++y) {
        for (int x = 0; x < 30; ++x) {
            const auto v = [](int c) -> std::uint8_t {
                return (c >= 10 && c <= 15) ? 0 : (c == 9 || c == 16) ? 128 : 255;
            };
            a.set(x, y, {v(x), v(x), v(x), 255});
            b.set(x, y, {v(x - 1), v(x - 1), v(x - 1), 255});
        }
    }
    CompareParams p;
    CompareResult r = compare_images(a, b, p);
    EXPECT_EQ(r.diff_pixels, 0);
    EXPECT_EQ(r.aa_pixels, 48);
    EXPECT_TRUE(r.pass);
    p.max_aa_pixels = 47;
    r = compare_images(a, b, p);
    EXPECT_FALSE(r.pass);
    EXPECT_THAT(r.failures.at(0), HasSubstr("48 anti-aliased pixels > --max-aa-pixels 47"));
}

TEST(CompareDiffImage, OverlayIsPixelmatchsOutput) {
    const auto [a, b] = two_spots();
    CompareParams p;
    p.ignore.push_back({0, 7, 1, 1});
    const CompareResult r = compare_images(a, b, p);
    const Image d = make_diff_image(r.expected, r.actual, r.classes, {});
    // Unchanged (100, 150, 200): luma 140.7793475, 255 + (luma - 255) * 0.1 = 243.58 -> 243.
    EXPECT_EQ(d.get(0, 0), (Rgba8{243, 243, 243, 255}));
    // Actual darker: diffColorAlt defaults to diffColor, red.
    EXPECT_EQ(d.get(2, 2), (Rgba8{255, 0, 0, 255}));
    const Rgb8 h = hatch_at(0, 7);
    EXPECT_EQ(d.get(0, 7), (Rgba8{h.r, h.g, h.b, 255}));
    DiffImageParams alt;
    alt.diff_color_alt = Rgb8{0, 255, 0};
    EXPECT_EQ(make_diff_image(r.expected, r.actual, r.classes, alt).get(7, 5),
              (Rgba8{0, 255, 0, 255}));
}

TEST(CompareDiffImage, HeatAmplifiesTheLargestChannelDifference) {
    const Image a(3, 1, {100, 100, 100, 255}), b(3, 1, {110, 100, 95, 255});
    const CompareResult r = compare_images(a, b, {});
    DiffImageParams p;
    p.mode = DiffMode::heat;
    // max |difference| 10, x4 = 40, hot ramp (3v, 3v - 255, 3v - 510) -> (120, 0, 0).
    EXPECT_EQ(make_diff_image(r.expected, r.actual, r.classes, p).get(1, 0),
              (Rgba8{120, 0, 0, 255}));
}

TEST(CompareDiffImage, SideBySideIsExpectedActualOverlay) {
    const auto [a, b] = two_spots();
    const CompareResult r = compare_images(a, b, {});
    DiffImageParams p;
    p.mode = DiffMode::side;
    const Image d = make_diff_image(r.expected, r.actual, r.classes, p);
    EXPECT_EQ(d.width(), 30);
    EXPECT_EQ(d.height(), 8);
    EXPECT_EQ(d.get(2, 2), grey);
    EXPECT_EQ(d.get(12, 2), black);
    EXPECT_EQ(d.get(22, 2), (Rgba8{255, 0, 0, 255}));
}

/// Flat 8x8 blocks with 1-px anti-aliased diagonal lines every 32 px, shifted by `shift`, with
/// semi-transparent columns: differing, similar and anti-aliased pixels in every row band.
Image striped(int width, int height, int shift) {
    Image image(width, height);
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const int t = ((x + shift - y) % 32 + 32) % 32;
            const double cover = std::clamp(1.5 - std::abs(t - 16), 0.0, 1.0);
            const auto mix = [cover](int c, int ink) {
                return static_cast<std::uint8_t>(c * (1 - cover) + ink * cover);
            };
            image.set(x, y,
                      {mix((x / 8 * 9) & 255, 0), mix((y / 8 * 7) & 255, 0),
                       mix(((x + y) / 16) & 255, 255),
                       static_cast<std::uint8_t>(x % 97 == 5 ? 128 + shift : 255)});
        }
    }
    return image;
}

TEST(CompareImages, ResultsAreTheSameForEveryThreadCount) {
    const Image a = striped(301, 517, 0), b = striped(301, 517, 1);
    CompareParams params;
    params.ignore.push_back({40, 100, 50, 60});
    params.threads = 1;
    const CompareResult one = compare_images(a, b, params);
    ASSERT_GT(one.diff_pixels, 1000);
    ASSERT_GT(one.aa_pixels, 100);
    ASSERT_GT(one.clusters.count, 5);
    // the serial passes, called one by one, are what compare_images reports
    std::vector<std::uint8_t> ignore(std::size_t(301) * 517, 0);
    for (int y = 100; y < 160; ++y) {
        for (int x = 40; x < 90; ++x) ignore[std::size_t(y) * 301 + std::size_t(x)] = 1;
    }
    EXPECT_EQ(one.classes, classify_pixels(a, b, ignore, params.pixel, 1));
    EXPECT_EQ(one.mse, mean_squared_error(a, b, ignore, 1));
    EXPECT_EQ(one.ssim, gaussian_ssim(a, b, ignore, 1));
    EXPECT_EQ(one.box_ssim, box_ssim(a, b, ignore, 1));
    for (const int threads : {2, 3, 8, 0}) {
        params.threads = threads;
        const CompareResult r = compare_images(a, b, params);
        EXPECT_EQ(r.classes, one.classes) << threads;
        EXPECT_EQ(r.diff_pixels, one.diff_pixels) << threads;
        EXPECT_EQ(r.aa_pixels, one.aa_pixels) << threads;
        EXPECT_EQ(r.ignored_pixels, one.ignored_pixels) << threads;
        // bit-identical doubles, not merely close
        EXPECT_EQ(r.mse, one.mse) << threads;
        EXPECT_EQ(r.ssim, one.ssim) << threads;
        EXPECT_EQ(r.box_ssim, one.box_ssim) << threads;
        EXPECT_EQ(r.clusters.count, one.clusters.count) << threads;
        EXPECT_EQ(r.clusters.largest, one.clusters.largest) << threads;
    }
}

}  // namespace
}  // namespace phasespace::compare

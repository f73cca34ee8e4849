#include "compare/ssim.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "compare/compare.h"
#include "io/png.h"

namespace phasespace::compare {
namespace {

using io::Image;

const std::string kDir = std::string(PHASESPACE_SOURCE_DIR) + "/tests/compare/skimage/";

nlohmann::json expected_values() {
    std::ifstream in(kDir + "expected.json");
    return nlohmann::json::parse(in);
}

TEST(GaussianSsim, MatchesScikitImageOnTheCommittedPairsTo1e6) {
    // values from tests/compare/skimage_reference.py (skimage 0.19 structural_similarity)
    const nlohmann::json j = expected_values();
    ASSERT_GE(j["ssim"].size(), 8u);
    for (const nlohmann::json& c : j["ssim"]) {
        const std::string name = c["name"];
        const Image a = io::read_png(kDir + name + ".a.png");
        const Image b = io::read_png(kDir + name + ".b.png");
        EXPECT_NEAR(gaussian_ssim(a, b), c["ssim"].get<double>(), 1e-6) << name;
        // symmetric in its arguments, and the same on every thread count
        EXPECT_NEAR(gaussian_ssim(b, a), c["ssim"].get<double>(), 1e-6) << name;
        EXPECT_EQ(gaussian_ssim(a, b, {}, 3), gaussian_ssim(a, b, {}, 1)) << name;
    }
}

TEST(GaussianSsim, TheCommittedPairsSpanTheRange) {
    // the reference values are not all near 1: the test would see a wrong formula
    const nlohmann::json j = expected_values();
    double lo = 1, hi = 0;
    for (const nlohmann::json& c : j["ssim"]) {
        lo = std::min(lo, c["ssim"].get<double>()), hi = std::max(hi, c["ssim"].get<double>());
    }
    EXPECT_LT(lo, 0.1);
    EXPECT_GT(hi, 0.99);
}

TEST(GaussianSsim, EqualImagesGiveExactlyOne) {
    Image a(40, 30);
    for (int y = 0; y < 30; ++y) {
        for (int x = 0; x < 40; ++x)
            a.set(x, y, {std::uint8_t(x * 6), std::uint8_t(y * 8), 9, 255});
    }
    EXPECT_EQ(gaussian_ssim(a, a), 1.0);
    EXPECT_EQ(gaussian_ssim(Image(5, 3, {1, 2, 3, 255}), Image(5, 3, {1, 2, 3, 255})), 1.0);
}

TEST(GaussianSsim, UniformImagesGiveTheLuminanceTerm) {
    // no variance: SSIM = (2 mu1 mu2 + C1) / (mu1^2 + mu2^2 + C1) per channel, then the mean
    const Image a(24, 20, {100, 50, 200, 255}), b(24, 20, {120, 50, 180, 255});
    const double c1 = (0.01 * 255) * (0.01 * 255);
    const auto l = [c1](double p, double q) { return (2 * p * q + c1) / (p * p + q * q + c1); };
    EXPECT_NEAR(gaussian_ssim(a, b), (l(100, 120) + 1.0 + l(200, 180)) / 3, 1e-12);
}

TEST(GaussianSsim, IgnoredPixelsTakeTheExpectedValue) {
    Image a(30, 30, {90, 90, 90, 255}), b = a;
    b.set(15, 15, {255, 0, 0, 255});
    ASSERT_LT(gaussian_ssim(a, b), 1.0);
    std::vector<std::uint8_t> ignore(900, 0);
    ignore[15 * 30 + 15] = 1;
    EXPECT_EQ(gaussian_ssim(a, b, ignore), 1.0);
}

TEST(GaussianSsim, CompareImagesReportsItAsSsimAndTheBoxOneApart) {
    const Image a = io::read_png(kDir + "shifted-lines.a.png");
    const Image b = io::read_png(kDir + "shifted-lines.b.png");
    const CompareResult r = compare_images(a, b, {});
    EXPECT_EQ(r.ssim, gaussian_ssim(a, b, {}, 0));
    EXPECT_EQ(r.box_ssim, box_ssim(a, b, {}, 0));
    EXPECT_NE(r.ssim, r.box_ssim);
}

TEST(GaussianSsim, MinSsimAloneDecidesTheVerdict) {
    const Image a = io::read_png(kDir + "one-pixel.a.png");
    const Image b = io::read_png(kDir + "one-pixel.b.png");
    CompareParams params;
    params.min_ssim = 0.99;  // one differing pixel, but the SSIM bound is the only one given
    CompareResult r = compare_images(a, b, params);
    EXPECT_EQ(r.diff_pixels, 1);
    EXPECT_TRUE(r.pass) << r.ssim;
    params.min_ssim = 0.9999999;
    r = compare_images(a, b, params);
    EXPECT_FALSE(r.pass);
    ASSERT_EQ(r.failures.size(), 1u);
    EXPECT_NE(r.failures[0].find("--min-ssim"), std::string::npos) << r.failures[0];
    // combined: both bounds must hold
    params.min_ssim = 0.99;
    params.max_diff_pixels = 0;
    r = compare_images(a, b, params);
    EXPECT_FALSE(r.pass);
    ASSERT_EQ(r.failures.size(), 1u);
    EXPECT_NE(r.failures[0].find("--max-diff-pixels"), std::string::npos) << r.failures[0];
}

}  // namespace
}  // namespace phasespace::compare

#include "compare/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace phasespace::compare {
namespace {

using io::Image;
using io::Rgba8;

TEST(CompareMetrics, EveryChannelOffByTenGivesRmsTenAndItsPsnr) {
    const Image a(7, 5, {100, 110, 120, 200}), b(7, 5, {110, 100, 130, 190});
    const double mse = mean_squared_error(a, b);
    EXPECT_DOUBLE_EQ(mse, 100.0);
    EXPECT_DOUBLE_EQ(rms_error(mse), 10.0);
    EXPECT_NEAR(psnr_db(mse), 10 * std::log10(65025.0 / 100.0), 1e-12);  // 28.1308 dB
    EXPECT_NEAR(psnr_db(mse), 28.1308, 1e-4);
}

TEST(CompareMetrics, RmsIsOverAllFourChannelsAsMatplotlib) {
    // One channel of one of 2 pixels off by 8: mean of (64, 0 x 7) = 8, rms = sqrt(8).
    Image a(2, 1, {0, 0, 0, 255}), b = a;
    b.set(1, 0, {0, 8, 0, 255});
    EXPECT_DOUBLE_EQ(rms_error(mean_squared_error(a, b)), std::sqrt(8.0));
}

TEST(CompareMetrics, IgnoredPixelsAreLeftOutOfTheMean) {
    Image a(2, 1, {0, 0, 0, 255}), b = a;
    b.set(1, 0, {0, 8, 0, 255});
    const std::vector<std::uint8_t> ignore_second{0, 1};
    EXPECT_DOUBLE_EQ(mean_squared_error(a, b, ignore_second), 0.0);
}

TEST(CompareMetrics, IdenticalImagesHaveInfinitePsnrAndSsimOne) {
    Image a(20, 13);
    for (int y = 0; y < 13; ++y) {
        for (int x = 0; x < 20; ++x)
            a.set(x, y, {std::uint8_t(x * 12), std::uint8_t(y * 19), 7, 255});
    }
    EXPECT_EQ(psnr_db(mean_squared_error(a, a)), std::numeric_limits<double>::infinity());
    EXPECT_DOUBLE_EQ(box_ssim(a, a), 1.0);
}

TEST(CompareMetrics, SsimOfAConstantLumaOffsetIsItsLuminanceTerm) {
    // Uniform images: variances and covariance 0, so SSIM = (2 mu1 mu2 + C1)/(mu1^2 + mu2^2 + C1).
    const Image a(16, 16, {100, 100, 100, 255}), b(16, 16, {120, 120, 120, 255});
    const double c1 = (0.01 * 255) * (0.01 * 255);
    const double mu1 = 100 * (0.299 + 0.587 + 0.114), mu2 = 120 * (0.299 + 0.587 + 0.114);
    EXPECT_NEAR(box_ssim(a, b), (2 * mu1 * mu2 + c1) / (mu1 * mu1 + mu2 * mu2 + c1), 1e-12);
}

TEST(CompareMetrics, SsimOfInvertedNoiseIsNegative) {
    Image a(32, 32), b(32, 32);
    unsigned s = 1;
    for (int y = 0; y < 32; ++y) {
        for (int x = 0; x < 32; ++x) {
            s = s * 1103515245u + 12345u;
            const auto v = std::uint8_t(s >> 24);
            a.set(x, y, {v, v, v, 255});
            b.set(x, y, {std::uint8_t(255 - v), std::uint8_t(255 - v), std::uint8_t(255 - v), 255});
        }
    }
    EXPECT_LT(box_ssim(a, b), 0.0);
}

/// SSIM straight from the definition: every 8x8 window at stride 4 inside the image.
double reference_box_ssim(const Image& a, const Image& b) {
    const auto luma = [](Rgba8 p) {
        const double t = p.a / 255.0;
        return 0.299 * (p.r * t + 255 * (1 - t)) + 0.587 * (p.g * t + 255 * (1 - t)) +
               0.114 * (p.b * t + 255 * (1 - t));
    };
    const double c1 = 6.5025, c2 = 58.5225;
    double total = 0;
    int windows = 0;
    for (int y0 = 0; y0 + 8 <= a.height(); y0 += 4) {
        for (int x0 = 0; x0 + 8 <= a.width(); x0 += 4) {
            double ma = 0, mb = 0;
            for (int y = y0; y < y0 + 8; ++y)
                for (int x = x0; x < x0 + 8; ++x) ma += luma(a.get(x, y)), mb += luma(b.get(x, y));
            ma /= 64, mb /= 64;
            double va = 0, vb = 0, cov = 0;
            for (int y = y0; y < y0 + 8; ++y) {
                for (int x = x0; x < x0 + 8; ++x) {
                    const double p = luma(a.get(x, y)) - ma, q = luma(b.get(x, y)) - mb;
                    va += p * p, vb += q * q, cov += p * q;
                }
            }
            va /= 64, vb /= 64, cov /= 64;
            total +=
                (2 * ma * mb + c1) * (2 * cov + c2) / ((ma * ma + mb * mb + c1) * (va + vb + c2));
            ++windows;
        }
    }
    return total / windows;
}

Image noise_image(int width, int height, unsigned seed) {
    Image image(width, height);
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            seed = seed * 1103515245u + 12345u;
            const auto v = std::uint8_t(seed >> 24);
            image.set(x, y,
                      {v, std::uint8_t(255 - v), std::uint8_t(v / 2), std::uint8_t(200 + v % 56)});
        }
    }
    return image;
}

TEST(CompareMetrics, SsimIsTheMeanOverEightByEightWindowsAtStrideFour) {
    // 13x9: windows at x0 = 0, 4 and y0 = 0 only; 16x16: 3 x 3 windows.
    for (const auto& [w, h] : {std::pair{13, 9}, std::pair{16, 16}, std::pair{37, 22}}) {
        const Image a = noise_image(w, h, 7), b = noise_image(w, h, 8);
        EXPECT_NEAR(box_ssim(a, b), reference_box_ssim(a, b), 1e-9) << w << "x" << h;
        Image c = a;
        c.set(3, 3, {0, 0, 0, 255});
        EXPECT_NEAR(box_ssim(a, c), reference_box_ssim(a, c), 1e-9) << w << "x" << h;
    }
}

std::vector<PixelClass> classes_from(const std::vector<std::string>& rows) {
    std::vector<PixelClass> c;
    for (const std::string& row : rows) {
        for (char ch : row) c.push_back(ch == '#' ? PixelClass::different : PixelClass::same);
    }
    return c;
}

TEST(CompareClusters, EightConnectedComponentsLargestFirst) {
    const auto classes = classes_from({
        "###.....#.",
        "###......#",
        "..........",
        ".....#....",
        "#.........",
    });
    const Clusters c = find_clusters(classes, 10, 5);
    EXPECT_EQ(c.count, 4);  // the 3x2 block, the diagonal pair, two singles
    ASSERT_EQ(c.largest.size(), 4u);
    EXPECT_EQ(c.largest[0], (Cluster{0, 0, 3, 2, 6}));
    EXPECT_EQ(c.largest[1], (Cluster{8, 0, 2, 2, 2}));
    EXPECT_EQ(c.largest[2], (Cluster{5, 3, 1, 1, 1}));  // ties keep top-down order
    EXPECT_EQ(c.largest[3], (Cluster{0, 4, 1, 1, 1}));
}

TEST(CompareClusters, AtMostTheRequestedNumberOfBoxes) {
    const auto classes = classes_from({"#.#.#.#.#.#.#"});
    const Clusters c = find_clusters(classes, 13, 1, 5);
    EXPECT_EQ(c.count, 7);
    EXPECT_EQ(c.largest.size(), 5u);
}

TEST(CompareClusters, AntialiasedAndIgnoredPixelsAreNotClusters) {
    const std::vector<PixelClass> classes{PixelClass::antialiased, PixelClass::ignored,
                                          PixelClass::different_darker};
    const Clusters c = find_clusters(classes, 3, 1);
    EXPECT_EQ(c.count, 1);
    EXPECT_EQ(c.largest[0], (Cluster{2, 0, 1, 1, 1}));
}

}  // namespace
}  // namespace phasespace::compare

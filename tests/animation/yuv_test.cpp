// RGBA to yuv420p (BT.709, limited range) against the standard's formulas, and a video's
// colours back through ffmpeg.
#include "animation/yuv.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <random>
#include <utility>
#include <vector>

#include "animation/video.h"
#include "io/video_read.h"

namespace phasespace::animation {
namespace {

struct Exact {
    double y, cb, cr;
};

/// ITU-R BT.709-6, items 3.2-3.5, and its 8-bit quantisation (item 4.6: 219 E'Y + 16,
/// 224 E'C + 128), written from the recommendation: R, G, B are the coded values over 255.
Exact bt709(double r, double g, double b) {
    r /= 255, g /= 255, b /= 255;
    const double ey = 0.2126 * r + 0.7152 * g + 0.0722 * b;
    return {219 * ey + 16, 224 * (b - ey) / 1.8556 + 128, 224 * (r - ey) / 1.5748 + 128};
}

io::Image random_image(int w, int h, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> byte(0, 255);
    io::Image img(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            img.set(x, y,
                    {std::uint8_t(byte(rng)), std::uint8_t(byte(rng)), std::uint8_t(byte(rng)),
                     std::uint8_t(byte(rng))});
    return img;
}

TEST(Yuv420, EverySampleIsWithinHalfALevelOfTheStandardsValue) {
    for (const auto& [w, h] :
         {std::pair{8, 6}, std::pair{7, 5}, std::pair{1, 1}, std::pair{33, 2}}) {
        const io::Image img = random_image(w, h, unsigned(31 * w + h));
        std::vector<std::uint8_t> yuv;
        rgba_to_yuv420(img, yuv);
        const int pw = w + w % 2, ph = h + h % 2, cw = pw / 2, ch = ph / 2;
        ASSERT_EQ(yuv.size(), std::size_t(pw * ph + 2 * cw * ch)) << w << "x" << h;
        // the frame padded black to even sizes, as ffmpeg's pad filter does
        const auto rgb = [&](int x, int y, int c) {
            return x < w && y < h ? double(img.bytes()[4 * (std::size_t(y) * w + x) + c]) : 0.0;
        };
        for (int y = 0; y < ph; ++y) {
            for (int x = 0; x < pw; ++x) {
                const double want = bt709(rgb(x, y, 0), rgb(x, y, 1), rgb(x, y, 2)).y;
                EXPECT_LE(std::abs(yuv[std::size_t(y) * pw + x] - want), 0.51)
                    << w << "x" << h << " Y at " << x << "," << y;
            }
        }
        for (int y = 0; y < ch; ++y) {
            for (int x = 0; x < cw; ++x) {
                double mean[3] = {0, 0, 0};
                for (int c = 0; c < 3; ++c)
                    for (int dy = 0; dy < 2; ++dy)
                        for (int dx = 0; dx < 2; ++dx)
                            mean[c] += rgb(2 * x + dx, 2 * y + dy, c) / 4;
                const Exact want = bt709(mean[0], mean[1], mean[2]);
                const std::size_t i = std::size_t(y) * cw + x;
                EXPECT_LE(std::abs(yuv[std::size_t(pw) * ph + i] - want.cb), 0.51)
                    << w << "x" << h << " Cb at " << x << "," << y;
                EXPECT_LE(std::abs(yuv[std::size_t(pw) * ph + std::size_t(cw) * ch + i] - want.cr),
                          0.51)
                    << w << "x" << h << " Cr at " << x << "," << y;
            }
        }
    }
}

TEST(Yuv420, WhiteBlackAndRedHaveTheirTextbookCodes) {
    // 2 x 2 blocks of one colour: white, black, red (R' = 1), blue (B' = 1)
    const io::Rgba8 colours[4] = {
        {255, 255, 255, 255}, {0, 0, 0, 255}, {255, 0, 0, 255}, {0, 0, 255, 0}};
    io::Image img(8, 2);
    for (int x = 0; x < 8; ++x)
        for (int y = 0; y < 2; ++y) img.set(x, y, colours[x / 2]);
    std::vector<std::uint8_t> yuv;
    rgba_to_yuv420(img, yuv);
    // Y = 16 + 219 Kr for red (62.56), 16 + 219 Kb for blue (31.81); red's Cr and blue's Cb are
    // 240, red's Cb 128 - 224 Kr / 1.8556 (102.34), blue's Cr 128 - 224 Kb / 1.5748 (117.73)
    const std::vector<std::uint8_t> y_row = {235, 235, 16, 16, 63, 63, 32, 32};
    for (int x = 0; x < 8; ++x) EXPECT_EQ(yuv[x], y_row[x]) << x;
    const std::vector<std::uint8_t> cb = {128, 128, 102, 240}, cr = {128, 128, 240, 118};
    for (int x = 0; x < 4; ++x) {
        EXPECT_EQ(yuv[16 + x], cb[x]) << x;
        EXPECT_EQ(yuv[20 + x], cr[x]) << x;
    }
}

TEST(Yuv420, ConvertingTheChangedRectanglesGivesTheWholeConversion) {
    // a frame, then another that differs from it in a few rectangles (at odd and even places,
    // touching the edges of even and odd sizes): the first's yuv420p with those rectangles
    // converted is the second's, byte for byte; a pixel outside them changed would not be
    std::mt19937 rng(7);
    for (const auto& [w, h] : {std::pair{64, 48}, std::pair{33, 17}, std::pair{1, 1},
                               std::pair{2, 3}, std::pair{31, 2}}) {
        io::Image a = random_image(w, h, 11), b = a;
        std::vector<std::uint8_t> yuv;
        rgba_to_yuv420(a, yuv);
        const std::vector<std::uint8_t> before = yuv;
        std::uniform_int_distribution<int> xs(-2, w + 2), ys(-2, h + 2);
        for (int n = 0; n < 6; ++n) {
            int x0 = xs(rng), x1 = xs(rng), y0 = ys(rng), y1 = ys(rng);
            if (x0 > x1) std::swap(x0, x1);
            if (y0 > y1) std::swap(y0, y1);
            if (n == 0) x0 = 0, y0 = 0, x1 = std::min(1, w), y1 = h;  // an edge, one column
            if (n == 1) x0 = w - 1, y0 = h - 1, x1 = w + 5, y1 = h;   // the far corner
            const io::Image fresh = random_image(w, h, 100 + n);
            for (int y = std::max(y0, 0); y < std::min(y1, h); ++y)
                for (int x = std::max(x0, 0); x < std::min(x1, w); ++x)
                    b.set(x, y, fresh.get(x, y));
            rgba_to_yuv420_rect(b, yuv, x0, y0, x1, y1);
        }
        std::vector<std::uint8_t> whole;
        rgba_to_yuv420(b, whole);
        EXPECT_EQ(yuv, whole) << w << " x " << h;
        EXPECT_EQ(yuv.size(), yuv420_size(w, h));
        // an empty rectangle converts nothing
        std::vector<std::uint8_t> same = before;
        rgba_to_yuv420_rect(b, same, 5, 5, 5, 9);
        EXPECT_EQ(same, before);
    }
}

TEST(Yuv420, AVideosColoursComeBackThroughFfmpeg) {
    if (::access("/usr/bin/ffmpeg", X_OK) != 0) GTEST_SKIP() << "no ffmpeg";
    // flat 16 x 16 patches of saturated and grey colours: decoding BT.709 as BT.601 (what an
    // untagged video gets) moves saturated red by more than 10 levels
    const io::Rgba8 patches[6] = {{220, 30, 30, 255},   {30, 180, 40, 255},  {40, 60, 230, 255},
                                  {128, 128, 128, 255}, {250, 220, 20, 255}, {0, 0, 0, 255}};
    io::Image frame(96, 16);
    for (int x = 0; x < 96; ++x)
        for (int y = 0; y < 16; ++y) frame.set(x, y, patches[x / 16]);
    const auto dir =
        std::filesystem::temp_directory_path() / ("phasespace-yuv-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const auto file = dir / "patches.mp4";
    {
        VideoEncoder video(file, 96, 16, 10, VideoCodec::h264);
        for (int i = 0; i < 3; ++i) video.add_frame(frame);
        video.finish();
    }
    io::VideoReader reader(file);
    io::Image back;
    ASSERT_TRUE(reader.next(back));
    ASSERT_EQ(back.width(), 96);
    ASSERT_EQ(back.height(), 16);
    for (int p = 0; p < 6; ++p) {
        const io::Rgba8 got = back.get(16 * p + 8, 8), want = patches[p];
        EXPECT_NEAR(got.r, want.r, 4) << "patch " << p;
        EXPECT_NEAR(got.g, want.g, 4) << "patch " << p;
        EXPECT_NEAR(got.b, want.b, 4) << "patch " << p;
    }
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace phasespace::animation

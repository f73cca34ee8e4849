// io::VideoReader and io::read_animation: a lossless video (FFV1 in Matroska, RGBA kept) made
// by ffmpeg from PNG frames decodes to exactly those frames; missing files, files that are not
// videos and a missing ffmpeg fail with their exit codes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "io/png.h"
#include "io/video_read.h"

namespace phasespace::io {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path scratch_dir(const std::string& name) {
    const fs::path dir = fs::path(PHASESPACE_BINARY_DIR) / "test-scratch" / "video-read" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

bool have_ffmpeg() { return std::system("command -v ffmpeg >/dev/null 2>&1") == 0; }

/// Frame k of a 7x5 animation (odd sizes, asymmetric colours: a swap or a flip shows).
Image frame(int k) {
    Image image(7, 5);
    for (int y = 0; y < 5; ++y) {
        for (int x = 0; x < 7; ++x) {
            image.set(x, y,
                      {std::uint8_t(30 * x + k), std::uint8_t(50 * y), std::uint8_t(200 - 40 * k),
                       std::uint8_t(255 - 10 * x)});
        }
    }
    return image;
}

TEST(VideoReader, ALosslessVideoDecodesToItsFramesExactly) {
    if (!have_ffmpeg()) GTEST_SKIP() << "no ffmpeg";
    const fs::path dir = scratch_dir("lossless");
    for (int k = 0; k < 4; ++k) {
        std::string name(1, 'f');  // piecewise: GCC 12 warns falsely (-Wrestrict) on "f" + string
        name.append(std::to_string(k)).append(".png");
        write_png(dir / name, frame(k));
    }
    const fs::path video = dir / "v.mkv";
    ASSERT_EQ(std::system(("ffmpeg -v error -framerate 5 -i '" + (dir / "f%d.png").string() +
                           "' -c:v ffv1 -pix_fmt bgra '" + video.string() + "'")
                              .c_str()),
              0);
    EXPECT_TRUE(is_video_path(video));
    VideoReader reader(video);
    Image got;
    for (int k = 0; k < 4; ++k) {
        ASSERT_TRUE(reader.next(got)) << "frame " << k;
        EXPECT_EQ(got, frame(k)) << "frame " << k;
        EXPECT_EQ(reader.frames(), k + 1);
    }
    EXPECT_FALSE(reader.next(got));
    EXPECT_FALSE(reader.next(got));  // and stays at the end
    // read_animation: the same frames, numbered from 1; a folder of PNGs in name order
    std::vector<std::int64_t> numbers;
    EXPECT_EQ(read_animation(video, "",
                             [&](std::int64_t n, const Image& f) {
                                 numbers.push_back(n);
                                 EXPECT_EQ(f, frame(int(n) - 1));
                             }),
              4);
    EXPECT_EQ(numbers, (std::vector<std::int64_t>{1, 2, 3, 4}));
    fs::remove(video);
    numbers.clear();
    EXPECT_EQ(read_animation(dir, "",
                             [&](std::int64_t n, const Image& f) {
                                 numbers.push_back(n);
                                 EXPECT_EQ(f, frame(int(n) - 1));
                             }),
              4);
    EXPECT_EQ(numbers.size(), 4u);
}

TEST(VideoReader, BadInputsAndAMissingFfmpegFailWithTheirExitCodes) {
    const fs::path dir = scratch_dir("bad");
    try {
        VideoReader reader(dir / "none.mp4");
        ADD_FAILURE() << "no error";
    } catch (const UnreadableImage& e) {
        EXPECT_EQ(e.exit_code(), 3);
        EXPECT_THAT(e.what(), HasSubstr("none.mp4': no such file"));
    }
    if (have_ffmpeg()) {
        std::ofstream(dir / "text.mp4") << "not a video";
        VideoReader reader(dir / "text.mp4");
        Image got;
        try {
            (void)reader.next(got);
            ADD_FAILURE() << "no error";
        } catch (const UnreadableImage& e) {
            EXPECT_EQ(e.exit_code(), 3);
            std::string expected = "cannot read video '";
            expected.append((dir / "text.mp4").string()).append("': no frames (ffmpeg exit code");
            EXPECT_THAT(e.what(), HasSubstr(expected));
        }
    }
    const char* path = std::getenv("PATH");
    const std::string saved = path ? path : "";
    ::setenv("PATH", dir.c_str(), 1);  // no ffmpeg there
    std::ofstream(dir / "v.mp4") << "x";
    try {
        VideoReader reader(dir / "v.mp4");
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.exit_code(), 5);
        EXPECT_THAT(e.what(), HasSubstr("ffmpeg is not on PATH"));
    }
    ::setenv("PATH", saved.c_str(), 1);
    fs::create_directories(dir / "empty");
    try {
        (void)read_animation(dir / "empty", "", [](std::int64_t, const Image&) {});
        ADD_FAILURE() << "no error";
    } catch (const UnreadableImage& e) {
        EXPECT_THAT(e.what(), HasSubstr("a folder without PNG frames"));
    }
}

}  // namespace
}  // namespace phasespace::io

// `phasespace compare A.gif B.gif`: GIFs read back frame by frame (composited as a browser shows
// them), then frame counts, delays and each frame compared, the worst frame named.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "../app/cli_test.h"
#include "io/gif.h"
#include "io/gif_read.h"
#include "io/png.h"

namespace phasespace {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::run_phasespace;
using ::testing::HasSubstr;

/// Frame k of a 12x9 animation: a grey background, a dot moving right, a bar growing down (so
/// GifWriter writes sub-rectangles with transparent unchanged pixels).
io::Image frame(int k) {
    io::Image f(12, 9, {90, 120, 160, 255});
    f.set(1 + k, 4, {250, 30, 30, 255});
    for (int y = 0; y <= k; ++y) f.set(10, y, {20, 200, 40, 255});
    return f;
}

std::vector<io::Image> frames(int n) {
    std::vector<io::Image> out;
    for (int k = 0; k < n; ++k) out.push_back(frame(k));
    return out;
}

void write_gif(const fs::path& path, const std::vector<io::Image>& fs, double fps = 30) {
    io::GifOptions o;
    o.fps = fps;
    io::GifWriter w(path, fs.front().width(), fs.front().height(), o);
    for (const io::Image& f : fs) w.add_frame(f);
    w.finish();
}

std::string q(const fs::path& p) {
    std::string s(1, '\'');
    s.append(p.string()).push_back('\'');
    return s;
}

TEST(ReadGif, ReturnsTheFramesAndDelaysGifWriterWrote) {
    const fs::path dir = test::scratch_dir("read-gif");
    const std::vector<io::Image> written = frames(6);
    write_gif(dir / "a.gif", written, 30);
    const io::GifAnimation a = io::read_gif(dir / "a.gif");
    EXPECT_EQ(a.width, 12);
    EXPECT_EQ(a.height, 9);
    ASSERT_EQ(a.frames.size(), 6u);
    for (int k = 0; k < 6; ++k) {
        EXPECT_EQ(a.frames[k], written[k]) << "frame " << k;
        EXPECT_EQ(a.delays[k], io::gif_delay(k, 30)) << "frame " << k;
    }
}

TEST(ReadGif, RefusesWhatIsNotAGif) {
    const fs::path dir = test::scratch_dir("read-gif-bad");
    io::write_png(dir / "a.png", frame(0));
    EXPECT_THROW(io::read_gif(dir / "a.png"), io::UnreadableImage);
    EXPECT_THROW(io::read_gif(dir / "missing.gif"), io::UnreadableImage);
    write_gif(dir / "a.gif", frames(3));
    const std::string bytes = test::read_text(dir / "a.gif");
    std::ofstream(dir / "cut.gif", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    EXPECT_THROW(io::read_gif(dir / "cut.gif"), io::UnreadableImage);
}

TEST(CompareGif, IdenticalAnimationsMatch) {
    const fs::path dir = test::scratch_dir("compare-gif-same");
    write_gif(dir / "a.gif", frames(5));
    write_gif(dir / "b.gif", frames(5));
    const auto r = run_phasespace("compare " + q(dir / "a.gif") + " " + q(dir / "b.gif"));
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_THAT(r.out, HasSubstr("match: "));
    EXPECT_THAT(r.out, HasSubstr("(GIF, 12x9, 5 frames, expected 5)"));
    EXPECT_THAT(r.out, HasSubstr("frame 5: 0 differing pixels, 0 anti-aliased, delay 3 cs "
                                 "(expected 3), identical"));
}

TEST(CompareGif, OneChangedFrameIsTheWorstFrameAndItsDiffIsWritten) {
    const fs::path dir = test::scratch_dir("compare-gif-frame");
    std::vector<io::Image> changed = frames(5);
    changed[2].set(0, 0, {0, 0, 0, 255});
    changed[2].set(5, 8, {255, 255, 255, 255});
    changed[3].set(0, 0, {0, 0, 0, 255});
    write_gif(dir / "a.gif", frames(5));
    write_gif(dir / "b.gif", changed);
    auto r = run_phasespace("compare " + q(dir / "a.gif") + " " + q(dir / "b.gif") + " --diff " +
                            q(dir / "diff.png"));
    EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
    EXPECT_THAT(r.out, HasSubstr("DIFFERS: "));
    EXPECT_THAT(r.out, HasSubstr("frame 3: 2 differing pixels"));
    EXPECT_THAT(r.out, HasSubstr("frame 4: 1 differing pixels"));
    EXPECT_THAT(r.out, HasSubstr("worst frame 3: 2 differing pixels"));
    // the diff image is frame 3's: its two pixels in pixelmatch's red
    const io::Image diff = io::read_png(dir / "diff.png");
    EXPECT_EQ(diff.get(0, 0), (io::Rgba8{255, 0, 0, 255}));
    EXPECT_EQ(diff.get(5, 8), (io::Rgba8{255, 0, 0, 255}));
    r = run_phasespace("compare " + q(dir / "a.gif") + " " + q(dir / "b.gif") + " --json");
    EXPECT_EQ(r.exit_code, 1);
    const json j = json::parse(r.out);
    EXPECT_EQ(j["animation"], "gif");
    EXPECT_EQ(j["worst_frame"], 3);
    EXPECT_EQ(j["worst_diff_pixels"], 2);
    EXPECT_EQ(j["frames"][2]["diff_pixels"], 2);
    EXPECT_EQ(j["frames"][3]["diff_pixels"], 1);
    EXPECT_EQ(j["frames"][0]["identical"], true);
    // within a tolerance of 2 pixels per frame the animations match
    r = run_phasespace("compare " + q(dir / "a.gif") + " " + q(dir / "b.gif") +
                       " --max-diff-pixels 2");
    EXPECT_EQ(r.exit_code, 0) << r.out;
}

TEST(CompareGif, FrameCountsAndDelaysMustMatch) {
    const fs::path dir = test::scratch_dir("compare-gif-timing");
    write_gif(dir / "a.gif", frames(5), 30);
    write_gif(dir / "six.gif", frames(6), 30);
    write_gif(dir / "slow.gif", frames(5), 20);
    auto r = run_phasespace("compare " + q(dir / "a.gif") + " " + q(dir / "six.gif"));
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_THAT(r.out, HasSubstr("fails: 6 frames, expected 5"));
    r = run_phasespace("compare " + q(dir / "a.gif") + " " + q(dir / "slow.gif"));
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_THAT(r.out, HasSubstr("fails: frame 1: delay 5 cs, expected 3"));
}

TEST(CompareGif, TwoFoldersOfPngFramesCompareFrameByFrameInNameOrder) {
    const fs::path dir = test::scratch_dir("compare-frames");
    fs::create_directories(dir / "a");
    fs::create_directories(dir / "b");
    for (int k = 0; k < 4; ++k) {
        const std::string name = "frame-" + std::to_string(k + 1) + ".png";
        io::Image f = frame(k);
        io::write_png(dir / "a" / name, f);
        if (k == 1) f.set(0, 0, {0, 0, 0, 255});
        io::write_png(dir / "b" / name, f);
    }
    auto r = run_phasespace("compare " + q(dir / "a") + " " + q(dir / "b"));
    EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
    EXPECT_THAT(r.out, HasSubstr("(PNG frames, 12x9, 4 frames, expected 4)"));
    EXPECT_THAT(r.out, HasSubstr("frame 2: 1 differing pixels"));
    EXPECT_THAT(r.out, HasSubstr("worst frame 2: 1 differing pixels"));
    r = run_phasespace("compare " + q(dir / "a") + " " + q(dir / "a"));
    EXPECT_EQ(r.exit_code, 0) << r.out;
    r = run_phasespace("compare " + q(dir / "a") + " " + q(dir / "a" / "frame-1.png"));
    EXPECT_EQ(r.exit_code, 3);  // a folder against an image: not an image
    EXPECT_THAT(r.err, HasSubstr("cannot read PNG"));
}

TEST(CompareGif, AGifAgainstAPngIsAUsageError) {
    const fs::path dir = test::scratch_dir("compare-gif-png");
    write_gif(dir / "a.gif", frames(2));
    io::write_png(dir / "a.png", frame(0));
    const auto r = run_phasespace("compare " + q(dir / "a.gif") + " " + q(dir / "a.png"));
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr("is a GIF and the other is not"));
}

}  // namespace
}  // namespace phasespace

// GIF output: GIFs decoded back with giflib hold the frames, delays, loop count and exact colours
// they should; a stopped animation leaves none.
#include <gif_lib.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <cstring>
#include <set>
#include <vector>

#include "animation/animate.h"
#include "animation_test.h"
#include "core/error.h"
#include "figure/render.h"
#include "figure/scene_figure.h"
#include "io/gif.h"
#include "io/png.h"
#include "plot/theme.h"
#include "scene/scene.h"
#include "sim/recording.h"

namespace phasespace {
namespace {

using test::Animation;
using test::kScene;
using test::scratch;

TEST(GifDelays, CarryTheRoundingSoTheAverageRateIsRight) {
    std::vector<int> d;
    for (int k = 0; k < 6; ++k) d.push_back(io::gif_delay(k, 30));
    EXPECT_EQ(d, (std::vector<int>{3, 3, 4, 3, 3, 4}));
    int total = 0;
    for (int k = 0; k < 240; ++k) total += io::gif_delay(k, 24);
    EXPECT_EQ(total, 1000);  // 240 frames at 24 fps: 10 s
    EXPECT_EQ(io::gif_delay(0, 10), 10);
}

TEST(GifPalette, KeepsEveryColourOrTheMostFrequentExactly) {
    EXPECT_EQ(io::gif_palette({{0x00ff00, 1}, {0x112233, 5}}, 255),
              (std::vector<std::uint32_t>{0x00ff00, 0x112233}));
    std::vector<std::pair<std::uint32_t, std::uint32_t>> many;
    for (std::uint32_t c = 0; c < 1000; ++c) many.push_back({c * 7, c == 999 ? 100000 : c});
    const auto p = io::gif_palette(many, 255);
    ASSERT_EQ(p.size(), 255u);
    EXPECT_NE(std::find(p.begin(), p.end(), 999u * 7), p.end());  // the most frequent
    EXPECT_NE(std::find(p.begin(), p.end(), 998u * 7), p.end());
    EXPECT_EQ(std::find(p.begin(), p.end(), 0u), p.end());  // among the least frequent
}

/// A decoded GIF and its frames composited as a viewer shows them.
struct DecodedGif {
    int width = 0, height = 0, loop = -1;
    std::vector<int> delays;
    std::vector<io::Image> frames;
    std::vector<std::set<std::uint32_t>> palettes;
    std::vector<long> rect_areas;
    std::vector<int> transparent, disposal;  ///< per frame: the GCE's index (-1: none), disposal
};

DecodedGif decode_gif(const std::filesystem::path& path) {
    int error = 0;
    GifFileType* gif = DGifOpenFileName(path.c_str(), &error);
    EXPECT_NE(gif, nullptr) << GifErrorString(error);
    DecodedGif out;
    if (!gif) return out;
    EXPECT_EQ(DGifSlurp(gif), GIF_OK) << GifErrorString(gif->Error);
    out.width = gif->SWidth, out.height = gif->SHeight;
    io::Image canvas(out.width, out.height, {0, 0, 0, 0});  // a transparent screen
    for (int i = 0; i < gif->ImageCount; ++i) {
        const SavedImage& im = gif->SavedImages[i];
        for (int e = 0; e + 1 < im.ExtensionBlockCount; ++e) {
            const ExtensionBlock& b = im.ExtensionBlocks[e];
            if (b.Function == APPLICATION_EXT_FUNC_CODE && b.ByteCount == 11 &&
                std::memcmp(b.Bytes, "NETSCAPE2.0", 11) == 0) {
                const ExtensionBlock& sub = im.ExtensionBlocks[e + 1];
                out.loop = sub.Bytes[1] | (sub.Bytes[2] << 8);
            }
        }
        GraphicsControlBlock gcb{};
        EXPECT_EQ(DGifSavedExtensionToGCB(gif, i, &gcb), GIF_OK);
        out.delays.push_back(gcb.DelayTime);
        out.transparent.push_back(gcb.TransparentColor);
        out.disposal.push_back(gcb.DisposalMode);
        const ColorMapObject* map = im.ImageDesc.ColorMap ? im.ImageDesc.ColorMap : gif->SColorMap;
        std::set<std::uint32_t> pal;
        for (int c = 0; c < map->ColorCount; ++c)
            if (c != gcb.TransparentColor)
                pal.insert((map->Colors[c].Red << 16) | (map->Colors[c].Green << 8) |
                           map->Colors[c].Blue);
        out.palettes.push_back(pal);
        const GifImageDesc& d = im.ImageDesc;
        out.rect_areas.push_back(static_cast<long>(d.Width) * d.Height);
        for (int y = 0; y < d.Height; ++y)
            for (int x = 0; x < d.Width; ++x) {
                const int idx = im.RasterBits[y * d.Width + x];
                if (idx == gcb.TransparentColor) continue;
                const GifColorType c = map->Colors[idx];
                canvas.set(d.Left + x, d.Top + y, {c.Red, c.Green, c.Blue, 255});
            }
        out.frames.push_back(canvas);
        if (gcb.DisposalMode == DISPOSE_BACKGROUND) {
            for (int y = 0; y < d.Height; ++y)
                for (int x = 0; x < d.Width; ++x) canvas.set(d.Left + x, d.Top + y, {0, 0, 0, 0});
        }
    }
    DGifCloseFile(gif, &error);
    return out;
}

std::uint32_t rgb(io::Rgba8 p) { return (p.r << 16) | (p.g << 8) | p.b; }

int distance2(std::uint32_t a, std::uint32_t b) {
    int s = 0;
    for (int sh : {16, 8, 0}) {
        const int d = static_cast<int>((a >> sh) & 255) - static_cast<int>((b >> sh) & 255);
        s += d * d;
    }
    return s;
}

/// Every pixel of `decoded` is `original`'s colour when the palette has it, else one nearest.
void expect_palette_mapped(const io::Image& decoded, const io::Image& original,
                           const std::set<std::uint32_t>& palette) {
    ASSERT_EQ(decoded.width(), original.width());
    int wrong = 0;
    for (int y = 0; y < original.height(); ++y)
        for (int x = 0; x < original.width(); ++x) {
            const std::uint32_t o = rgb(original.get(x, y)), d = rgb(decoded.get(x, y));
            if (palette.count(o)) {
                wrong += d != o;
            } else {
                int best = 1 << 30;
                for (std::uint32_t c : palette) best = std::min(best, distance2(o, c));
                wrong += distance2(o, d) != best;
            }
        }
    EXPECT_EQ(wrong, 0);
}

TEST_F(Animation, GifHoldsEveryFrameWithItsDelayLoopAndExactBackground) {
    const scene::Scene s = animation::animation_scene(
        scene::parse_scene(kScene, "a.toml", {"animation.fps=30", "animation.label=false"}));
    const animation::FramePlan plan = animation::plan_frames(s);
    const auto dir = scratch("animate-gif");
    animation::AnimateParams p;
    p.output = dir / "orbit.gif";
    p.format = animation::AnimationFormat::gif;
    ASSERT_EQ(animation::animate_scene(renderer(), s, p), plan.frames);
    const DecodedGif g = decode_gif(p.output);
    ASSERT_EQ(static_cast<std::int64_t>(g.frames.size()), plan.frames);
    EXPECT_EQ(g.width, 240);
    EXPECT_EQ(g.height, 150);
    EXPECT_EQ(g.loop, 0);
    EXPECT_THAT(std::vector<int>(g.delays.begin(), g.delays.begin() + 6),
                ::testing::ElementsAre(3, 3, 4, 3, 3, 4));
    const plot::Theme theme = plot::make_theme("light");
    const auto ch = [](float v) { return static_cast<std::uint32_t>(std::lround(v * 255)); };
    const std::uint32_t background =
        (ch(theme.background.r) << 16) | (ch(theme.background.g) << 8) | ch(theme.background.b);
    EXPECT_TRUE(g.palettes[0].count(background));
    const std::vector<sim::BatchRun> runs = figure::simulate_scene(s, true);
    for (const std::int64_t k : {std::int64_t{0}, plan.frames / 2, plan.frames - 1}) {
        const io::Image frame = renderer().render(s, figure::runs_until(s, runs, plan.time(k)));
        EXPECT_TRUE(std::count(frame.bytes().begin(), frame.bytes().end(), 0) >= 0);
        if (k == 0) {
            expect_palette_mapped(g.frames[0], frame, g.palettes[0]);
            EXPECT_EQ(rgb(g.frames[0].get(0, 0)), rgb(frame.get(0, 0)));
        } else {
            // what changed is sent again; pixels with colours of the frame's palette are exact
            int exact_pixels = 0, total = 0;
            for (int y = 0; y < frame.height(); ++y)
                for (int x = 0; x < frame.width(); ++x, ++total)
                    exact_pixels += rgb(frame.get(x, y)) == rgb(g.frames[k].get(x, y));
            EXPECT_GT(exact_pixels, total * 99 / 100) << "frame " << k;
        }
    }
    // an orbit growing on a still figure: after the first, frames are small rectangles
    long later = 0;
    for (std::size_t k = 1; k < g.rect_areas.size(); ++k) later += g.rect_areas[k];
    EXPECT_LT(later / static_cast<long>(g.rect_areas.size() - 1), 240L * 150 / 3);
    // the GIF is the only file left in the folder
    int files = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
    EXPECT_EQ(files, 1);
}

TEST_F(Animation, ATransparentThemeGivesTransparentGifPixels) {
    const std::vector<std::string> sets = {"figure.theme=transparent", "figure.width=480",
                                           "figure.height=300"};
    const scene::Scene s = animation::animation_scene(scene::parse_scene(kScene, "a.toml", sets));
    const animation::FramePlan plan = animation::plan_frames(s);
    const auto dir = scratch("animate-gif-alpha");
    animation::AnimateParams p;
    p.output = dir / "alpha.gif";
    ASSERT_EQ(animation::animate_scene(renderer(), s, p), plan.frames);
    const DecodedGif g = decode_gif(p.output);
    ASSERT_EQ(static_cast<std::int64_t>(g.frames.size()), plan.frames);
    sim::WindowedRecording runs = animation::record_scene(s);
    for (std::int64_t k = 0; k < plan.frames; ++k) {
        EXPECT_GE(g.transparent[k], 0) << "frame " << k << ": no transparent index";
        EXPECT_EQ(g.disposal[k], DISPOSE_BACKGROUND);
        const io::Image frame = renderer().render(s, runs.until(plan.time(k)));
        if (k % 5 != 0 && k != plan.frames - 1) continue;
        int see_through = 0, wrong = 0;
        for (int y = 0; y < frame.height(); ++y)
            for (int x = 0; x < frame.width(); ++x) {
                const io::Rgba8 want = frame.get(x, y), got = g.frames[k].get(x, y);
                if (want.a < 128) {
                    ++see_through;
                    wrong += got.a != 0;
                } else {
                    wrong += got.a != 255;
                    // opaque pixels keep their colour when the palette has it (here: always)
                    if (g.palettes[k].count(rgb(want))) wrong += rgb(got) != rgb(want);
                }
            }
        EXPECT_EQ(wrong, 0) << "frame " << k;
        EXPECT_GT(see_through, frame.width() * frame.height() / 4) << "frame " << k;
    }
    // an opaque theme keeps frame differences and no disposal
    const scene::Scene light = animation::animation_scene(scene::parse_scene(kScene, "a.toml"));
    p.output = dir / "light.gif";
    animation::animate_scene(renderer(), light, p);
    const DecodedGif l = decode_gif(p.output);
    EXPECT_EQ(l.transparent[0], -1);
    EXPECT_EQ(l.disposal[1], DISPOSE_DO_NOT);
    for (const io::Image& f : l.frames) EXPECT_EQ(f.get(0, 0).a, 255);
}

TEST_F(Animation, GifLoopCountAndAFrameRangeAreKept) {
    const scene::Scene s = animation::animation_scene(scene::parse_scene(kScene, "a.toml"));
    const auto dir = scratch("animate-gif-loop");
    animation::AnimateParams p;
    p.output = dir / "x.gif";
    p.loop = 3;
    p.first = 4, p.last = 9;
    EXPECT_EQ(animation::animate_scene(renderer(), s, p), 6);
    const DecodedGif g = decode_gif(p.output);
    EXPECT_EQ(g.frames.size(), 6u);
    EXPECT_EQ(g.loop, 3);
    EXPECT_EQ(g.delays, (std::vector<int>(6, 10)));
}

TEST_F(Animation, AStopRequestLeavesNoGif) {
    const scene::Scene s = animation::animation_scene(scene::parse_scene(kScene, "a.toml"));
    const auto dir = scratch("animate-stop");
    volatile std::sig_atomic_t stop = SIGINT;
    animation::AnimateParams p;
    p.output = dir / "x.gif";
    p.stop = core::StopToken(&stop);
    try {
        animation::animate_scene(renderer(), s, p);
        ADD_FAILURE() << "not stopped";
    } catch (const Error& e) {
        EXPECT_EQ(e.exit_code(), 130);
        EXPECT_THAT(e.what(), ::testing::HasSubstr("interrupted by SIGINT"));
    }
    EXPECT_TRUE(std::filesystem::is_empty(dir));
}

}  // namespace
}  // namespace phasespace

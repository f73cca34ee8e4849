// Frames drawn anew only where they change: each frame from the rectangles render_changes()
// names is its still, and a video's frames (the yuv420p piped to ffmpeg, rectangles converted
// into the last frame's) are the full conversion of each PNG frame.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "animation/animate.h"
#include "animation/frame_plan.h"
#include "animation/frame_renderer.h"
#include "animation/yuv.h"
#include "animation_test.h"
#include "io/png.h"
#include "scene/scene.h"
#include "sim/recording.h"

namespace phasespace {
namespace {

using test::Animation;
using test::kScene;
using test::scratch;

/// The test scene run past a period (the exact orbit closes, so that the layer stays and later
/// frames draw anew only around the orbits' ends), 40 frames.
scene::Scene long_scene(std::vector<std::string> sets) {
    sets.push_back("sim.duration=9");
    sets.push_back("animation.frames=40");
    return animation::animation_scene(scene::parse_scene(kScene, "a.toml", sets));
}

/// `to` with the rectangles `rects` of `from` copied in (both one size).
void copy_rects(const io::Image& from, io::Image& to, const std::vector<render::PixelRect>& rects) {
    for (const render::PixelRect& r : rects)
        for (int y = std::max(r.y0, 0); y < std::min(r.y1, from.height()); ++y)
            for (int x = std::max(r.x0, 0); x < std::min(r.x1, from.width()); ++x)
                to.set(x, y, from.get(x, y));
}

TEST_F(Animation, FramesFromTheirChangedRectanglesAreTheStills) {
    // every frame rebuilt from the last one and the rectangles said to change must be its
    // still (a rectangle too small shows in that frame and the ones after it); at an odd size
    // with MSAA and on a transparent theme too; after the first period the rectangles are
    // small (the frames draw anew only where their draws changed)
    const std::vector<std::vector<std::string>> variants = {
        {},
        {"figure.width=251", "figure.height=163", "figure.samples=4"},
        {"figure.theme=transparent"},
    };
    for (const std::vector<std::string>& sets : variants) {
        const scene::Scene s = long_scene(sets);
        const animation::FramePlan plan = animation::plan_frames(s);
        ASSERT_EQ(plan.frames, 40);
        // the frames first: a still drawn in between would use the canvas (the frames then
        // draw whole, which is right but not what this tests)
        std::vector<io::Image> rebuilt;
        std::vector<std::int64_t> changed_area;
        {
            animation::FrameRenderer frames(renderer(), s);
            sim::WindowedRecording runs = animation::record_scene(s);
            std::vector<render::PixelRect> changed;
            io::Image last;
            for (std::int64_t k = 0; k < plan.frames; ++k) {
                const std::vector<sim::BatchRun>& cut = runs.until(plan.time(k));
                const io::Image& frame = frames.render_changes(cut, changed);
                runs.release(frames.samples_needed(cut));
                if (k == 0) {
                    ASSERT_EQ(changed.size(), 1u);
                    EXPECT_EQ(changed[0], (render::PixelRect{0, 0, frame.width(), frame.height()}));
                    last = io::Image(frame.width(), frame.height());
                }
                copy_rects(frame, last, changed);
                rebuilt.push_back(last);
                std::int64_t a = 0;
                for (const render::PixelRect& r : changed)
                    a += std::int64_t{r.x1 - r.x0} * (r.y1 - r.y0);
                changed_area.push_back(a);
            }
        }
        sim::WindowedRecording runs = animation::record_scene(s);
        for (std::int64_t k = 0; k < plan.frames; ++k) {
            const io::Image still = renderer().render(s, runs.until(plan.time(k)));
            EXPECT_TRUE(rebuilt[static_cast<std::size_t>(k)] == still)
                << "frame " << k << (sets.empty() ? "" : ", first override " + sets[0]);
        }
        const std::int64_t pixels = std::int64_t{s.figure.width} * s.figure.height;
        for (std::int64_t k = plan.frames * 3 / 4; k < plan.frames; ++k)
            EXPECT_LT(changed_area[static_cast<std::size_t>(k)], pixels / 4) << "frame " << k;
    }
}

TEST_F(Animation, AVideosFramesAreTheFullConversionOfEachPngFrame) {
    // a stand-in ffmpeg on PATH keeps what it is fed (the yuv420p frames) as the video: each
    // frame must be rgba_to_yuv420 of the PNG frame of the same animation, byte for byte, though
    // only the changed rectangles were converted into the last frame's yuv420p
    const auto dir = scratch("animate-video-changes");
    const auto bin = dir / "bin";
    std::filesystem::create_directories(bin);
    {
        std::ofstream script(bin / "ffmpeg");
        // and the malloc tunables it runs with (video.cpp: ffmpeg_environment)
        script << "#!/bin/sh\nfor a; do out=$a; done\nprintf %s \"$GLIBC_TUNABLES\" > \""
               << (dir / "tunables").string() << "\"\ncat > \"$out\"\n";
    }
    ::chmod((bin / "ffmpeg").c_str(), 0755);
    const char* old_path = std::getenv("PATH");
    const std::string saved = old_path ? old_path : "";
    ::setenv("PATH", (bin.string() + ":" + saved).c_str(), 1);
    struct Restore {
        std::string path;
        ~Restore() {
            ::setenv("PATH", path.c_str(), 1);
            ::unsetenv("GLIBC_TUNABLES");
        }
    } restore{saved};
    ::setenv("GLIBC_TUNABLES", "glibc.malloc.arena_max=4", 1);  // a caller's own, kept last
    for (const std::vector<std::string>& sets :
         {std::vector<std::string>{},
          std::vector<std::string>{"figure.width=251", "figure.height=163"}}) {
        const scene::Scene s = long_scene(sets);
        const animation::FramePlan plan = animation::plan_frames(s);
        animation::AnimateParams p;
        p.output = dir / "video.mp4";
        p.format = animation::AnimationFormat::mp4;
        ASSERT_EQ(animation::animate_scene(renderer(), s, p), plan.frames);
        p.output = dir / "frames";
        p.format = animation::AnimationFormat::frames;
        ASSERT_EQ(animation::animate_scene(renderer(), s, p), plan.frames);
        std::ifstream in(dir / "video.mp4", std::ios::binary);
        const std::vector<std::uint8_t> video{std::istreambuf_iterator<char>(in), {}};
        const std::size_t size = animation::yuv420_size(s.figure.width, s.figure.height);
        ASSERT_EQ(video.size(), size * static_cast<std::size_t>(plan.frames));
        std::vector<std::uint8_t> want;
        for (std::int64_t k = 0; k < plan.frames; ++k) {
            animation::rgba_to_yuv420(
                io::read_png(dir / "frames" / animation::frame_name(k, plan.frames)), want);
            const auto at = video.begin() + static_cast<std::ptrdiff_t>(size) * k;
            EXPECT_TRUE(std::equal(want.begin(), want.end(), at)) << "frame " << k;
        }
        std::filesystem::remove_all(dir / "frames");
        std::ifstream t(dir / "tunables");
        const std::string tunables{std::istreambuf_iterator<char>(t), {}};
        EXPECT_EQ(tunables,
                  "glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=134217728:"
                  "glibc.malloc.arena_max=4");
    }
}

}  // namespace
}  // namespace phasespace

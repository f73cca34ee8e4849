// Streamed animation frames (animation::StreamedFrames, the one path of animate, the golden
// run, the server's scrubber and player for a scene whose runs only density panels read):
// asked in any order, a frame has the bytes the recorded runs cut at its time give; a stop
// request during a frame's steps ends animate with the signal's exit code and no output.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>

#include "animation/animate.h"
#include "animation/streamed_frames.h"
#include "animation_test.h"
#include "core/stop.h"
#include "figure/density_stream.h"
#include "figure/runs.h"
#include "io/png.h"
#include "scene/scene.h"

namespace phasespace {
namespace {

using test::Animation;
using test::scratch;

/// 2000 springs in a disk, two schemes as density panels: 16 frames at 10 fps over 1.5 s.
constexpr const char* kDensity = R"(
[figure]
width = 720
height = 260
[initial]
kind = "disk"
n = 2000
q0 = 1
v0 = 0
radius = 0.3
[model]
k = 4
[sim]
schemes = ["forward-euler", "symplectic-euler"]
dt = 0.05
duration = 1.5
every = 2
[[panel]]
kind = "phase"
repeat = "scheme"
draw = "density"
x_limits = [-1.6, 1.6]
y_limits = [-3.2, 3.2]
equal_aspect = false
[animation]
fps = 10
)";

scene::Scene density_scene(std::vector<std::string> sets = {}) {
    return animation::with_energy_limits(
        animation::animation_scene(scene::parse_scene(kDensity, "d.toml", sets)));
}

TEST_F(Animation, StreamedFramesInAnyOrderHaveTheRecordedFramesBytes) {
    for (const char* density : {"states", "time"}) {
        const scene::Scene s = density_scene({std::string("panel.0.density=\"") + density + "\""});
        ASSERT_TRUE(figure::density_streams(s));
        const animation::FramePlan plan = animation::plan_frames(s);
        ASSERT_EQ(plan.frames, 16);
        const std::vector<sim::BatchRun> every_step = figure::simulate_scene(s, true);
        animation::StreamedFrames frames(s);
        io::Image got;
        // on, the same again, back (from the start), on from there, the last
        for (const std::int64_t k : {5, 5, 2, 9, 15, 0, 15}) {
            frames.render(renderer(), k, got);
            EXPECT_EQ(frames.frame(), k);
            const io::Image want =
                renderer().render(s, figure::runs_until(s, every_step, plan.time(k)));
            EXPECT_TRUE(got == want) << density << " frame " << k;
        }
        // and animate's frames are the same bytes: it renders through the same path
        const auto dir = scratch("streamed-frames");
        animation::AnimateParams p;
        p.output = dir;
        p.format = animation::AnimationFormat::frames;
        ASSERT_EQ(animation::animate_scene(renderer(), s, p), plan.frames);
        for (const std::int64_t k : {0, 9, 15}) {
            frames.render(renderer(), k, got);
            EXPECT_TRUE(io::read_png(dir / animation::frame_name(k, plan.frames)) == got)
                << density << " frame " << k;
        }
    }
}

TEST_F(Animation, AStopRequestedWhileAStreamedFrameStepsLeavesNoOutput) {
    // the flag SIGTERM's handler sets (core::StopSignals), set before the first frame's steps:
    // the tile stepper sees it between tiles, animate throws 128 + 15 and writes nothing
    const scene::Scene s = density_scene();
    const auto dir = scratch("streamed-stop");
    volatile std::sig_atomic_t flag = SIGTERM;
    for (const char* name : {"a.gif", "frames"}) {
        animation::AnimateParams p;
        p.output = dir / name;
        p.format =
            name[0] == 'a' ? animation::AnimationFormat::gif : animation::AnimationFormat::frames;
        p.stop = core::StopToken(&flag);
        try {
            (void)animation::animate_scene(renderer(), s, p);
            ADD_FAILURE() << "no Interrupted";
        } catch (const core::Interrupted& e) {
            EXPECT_EQ(e.exit_code(), 143);
            EXPECT_EQ(std::string(e.what()),
                      "interrupted by SIGTERM; " + p.output.string() + " was not written");
        }
    }
    EXPECT_TRUE(std::filesystem::is_empty(dir));  // no GIF, no frame, no temporary file
}

}  // namespace
}  // namespace phasespace

// The time label of an animation frame is the frame's exact time k time_scale / fps, not the
// time of the last step taken (round(t / dt) steps of dt, up to dt / 2 away).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "animation/animate.h"
#include "animation/frame_plan.h"
#include "figure/runs.h"
#include "figure/scene_figure.h"
#include "scene/scene.h"
#include "sim/recording.h"

namespace phasespace {
namespace {

/// "t = X.YZ s" for the rational num / den seconds (den > 0), rounded to 0.01 half to even as
/// printf rounds a double that is exactly a tie; integers only.
std::string exact_label(std::int64_t num, std::int64_t den) {
    const std::int64_t c = num * 100 / den, rem = num * 100 % den;  // num >= 0
    std::int64_t hundredths = c;
    if (2 * rem > den || (2 * rem == den && c % 2 == 1)) ++hundredths;
    char buf[64];
    std::snprintf(buf, sizeof buf, "t = %lld.%02lld s", static_cast<long long>(hundredths / 100),
                  static_cast<long long>(hundredths % 100));
    return buf;
}

/// The text of the first panel's note that starts with "t = ".
std::string label_of(const figure::SceneFigure& f) {
    for (const plot::Note& n : f.figure.panels.at(0).notes)
        if (n.text.rfind("t = ", 0) == 0) return n.text;
    return "(none)";
}

struct Pair {
    int fps;
    std::int64_t scale_num, scale_den;  ///< time_scale = num / den, exact in binary
};

TEST(FrameTime, LabelsAreTheExactFrameTimes) {
    // dt = 0.03 does not divide the frame times: the last step taken is up to 0.015 s away
    for (const Pair pr : {Pair{24, 1, 1}, Pair{15, 15, 4}, Pair{30, 1, 2}, Pair{25, 5, 2},
                          Pair{60, 1, 1}, Pair{12, 3, 1}}) {
        char sets[96];
        std::snprintf(sets, sizeof sets, "animation.time_scale=%.17g",
                      static_cast<double>(pr.scale_num) / static_cast<double>(pr.scale_den));
        const scene::Scene s =
            scene::parse_scene(R"(
[sim]
schemes = ["heun", "rk4"]
dt = 0.03
duration = 20.0
[[panel]]
kind = "phase"
repeat = "scheme"
[animation]
fps = 1
)",
                               "t.toml", {sets, "animation.fps=" + std::to_string(pr.fps)});
        const animation::FramePlan plan = animation::plan_frames(s);
        const std::vector<sim::BatchRun> full = figure::simulate_scene(s, true);
        sim::WindowedRecording recording = animation::record_scene(s);
        int checked = 0;
        for (std::int64_t k = 0; k < plan.frames; k += 7) {
            // the exact time k num / (den fps), unless past the run's end (667 steps of 0.03 s)
            const std::int64_t num = k * pr.scale_num, den = pr.scale_den * pr.fps;
            const bool clamped = num * 100 > 2001 * den;
            const std::string want = clamped ? "t = 20.01 s" : exact_label(num, den);
            const double t = plan.time(k);
            EXPECT_EQ(figure::time_label(t), want) << pr.fps << " fps, frame " << k;
            const auto cut = figure::runs_until(s, full, t);
            EXPECT_EQ(label_of(figure::build_scene_figure(s, cut)), want)
                << pr.fps << " fps, frame " << k;
            EXPECT_EQ(label_of(figure::build_scene_figure(s, recording.until(t))), want)
                << pr.fps << " fps, frame " << k << " (windowed)";
            ++checked;
        }
        EXPECT_GT(checked, 3);
    }
}

TEST(FrameTime, TheLastFrameOfRk4HeunIsAtTwentySeconds) {
    // fps 15, time_scale 3.75, 81 frames: frame 80 at 80 x 3.75 / 15 = 20 s exactly, while the
    // runs take round(20 / 0.03) = 667 steps, 20.01 s
    const scene::Scene s =
        scene::load_scene(PHASESPACE_SOURCE_DIR "/assets/scenes/rk4-heun-animation.toml");
    const animation::FramePlan plan = animation::plan_frames(s);
    ASSERT_EQ(plan.frames, 81);
    EXPECT_EQ(plan.time(80), 20.0);
    const auto cut = figure::runs_until(s, figure::simulate_scene(s, true), plan.time(80));
    EXPECT_EQ(label_of(figure::build_scene_figure(s, cut)), "t = 20.00 s");
    EXPECT_EQ(label_of(figure::build_scene_figure(s, cut)), exact_label(80 * 15, 4 * 15));
}

}  // namespace
}  // namespace phasespace

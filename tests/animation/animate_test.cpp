// Animation frames: frame k is the still of the run cut at its time, and the scene's recording
// holds exactly the samples those stills read.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <set>

#include "animation/animate.h"
#include "animation_test.h"
#include "figure/render.h"
#include "figure/scene_figure.h"
#include "figure/schemes.h"
#include "io/png.h"
#include "plot/theme.h"
#include "scene/scene.h"
#include "sim/recording.h"

namespace phasespace {
namespace {

using test::Animation;
using test::exact;
using test::kScene;
using test::scratch;

TEST(FramePlan, FramesCoverTheRunOrWhatTheTableSays) {
    const scene::Scene s = scene::parse_scene(kScene, "a.toml");
    const animation::FramePlan p = animation::plan_frames(s);
    EXPECT_DOUBLE_EQ(p.run_end, 2.3);  // round(2.3 / 0.05) * 0.05 and round(2.3 / 0.02) * 0.02
    EXPECT_EQ(p.frames, 24);           // t = 0, 0.1, ..., 2.3
    EXPECT_DOUBLE_EQ(p.time(0), 0);
    EXPECT_DOUBLE_EQ(p.time(7), 0.7);
    EXPECT_DOUBLE_EQ(p.time(23), 2.3);
    const auto with = [&](const char* set) {
        return animation::plan_frames(scene::parse_scene(kScene, "a.toml", {set}));
    };
    EXPECT_EQ(with("animation.frames=5").frames, 5);
    EXPECT_EQ(with("animation.duration=1.25").frames, 13);  // round(12.5), half away from zero
    const animation::FramePlan slow = with("animation.time_scale=0.5");
    EXPECT_EQ(slow.frames, 47);
    EXPECT_DOUBLE_EQ(slow.time(3), 0.15);
    // the last frame clamps to the run's end
    EXPECT_DOUBLE_EQ(with("animation.frames=100").time(99), 2.3);
}

TEST(FrameNames, ZeroPaddedToTheFrameCountAtLeastFive) {
    EXPECT_EQ(animation::frame_name(0, 24), "frame_00001.png");
    EXPECT_EQ(animation::frame_name(99999, 100000), "frame_100000.png");
    EXPECT_EQ(animation::frame_name(41, 1234567), "frame_0000042.png");
}

TEST_F(Animation, FrameKIsTheRenderOfTheSceneRunUntilItsTime) {
    for (const std::vector<std::string>& sets :
         {std::vector<std::string>{}, std::vector<std::string>{"animation.trail=0.4"}}) {
        const scene::Scene s =
            animation::animation_scene(scene::parse_scene(kScene, "a.toml", sets));
        const animation::FramePlan plan = animation::plan_frames(s);
        const std::vector<sim::BatchRun> runs = figure::simulate_scene(s, true);
        io::Image previous;
        for (const std::int64_t k : {1, 7, 13, 23}) {
            const double t = plan.time(k);
            const io::Image frame = renderer().render(s, figure::runs_until(s, runs, t));
            std::vector<std::string> still_sets = sets;
            still_sets.push_back("sim.duration=" + exact(t));
            const io::Image still =
                renderer().render(scene::parse_scene(kScene, "a.toml", still_sets));
            EXPECT_TRUE(frame == still) << "frame " << k << " at t = " << t;
            EXPECT_FALSE(frame == previous) << "frame " << k << " shows nothing new";
            previous = frame;
        }
    }
}

TEST_F(Animation, AnimatedFramesHaveTheBytesOfRendersStoppedAtTheirTimes) {
    // animate keeps the finished pieces of the orbits in a layer and draws only what is new; its
    // frames must still be the stills of the scene run until each frame's time
    const std::vector<std::vector<std::string>> variants = {
        {},
        {"figure.width=640", "figure.height=360"},
        {"animation.trail=0.4"},
        {"animation.time_scale=0.5", "figure.samples=4"},
        {"initial.kind=\"ring\"", "initial.n=5", "sim.every=1", "sim.dt=0.01"},
        // 1 200 orbits: drawn by the CPU line path (figure::cpu_lines_min_segments)
        {"initial.kind=\"ring\"", "initial.n=300"},
    };
    for (const std::vector<std::string>& sets : variants) {
        const scene::Scene s =
            animation::animation_scene(scene::parse_scene(kScene, "a.toml", sets));
        EXPECT_EQ(figure::cpu_lines_min_segments(s),
                  sets.size() == 2 && sets[1] == "initial.n=300" ? 0 : -1);
        const animation::FramePlan plan = animation::plan_frames(s);
        const auto dir = scratch("animate-vs-render");
        animation::AnimateParams p;
        p.output = dir;
        p.format = animation::AnimationFormat::frames;
        ASSERT_EQ(animation::animate_scene(renderer(), s, p), plan.frames);
        for (const std::int64_t k :
             {std::int64_t{1}, std::int64_t{2}, std::int64_t{5}, std::int64_t{8}, std::int64_t{10},
              std::int64_t{13}, plan.frames - 1}) {
            const io::Image frame = io::read_png(dir / animation::frame_name(k, plan.frames));
            std::vector<std::string> still_sets = sets;
            still_sets.push_back("sim.duration=" + exact(plan.time(k)));
            const io::Image still =
                renderer().render(scene::parse_scene(kScene, "a.toml", still_sets));
            EXPECT_TRUE(frame == still)
                << "frame " << k << " at t = " << plan.time(k) << " with " << sets.size()
                << " overrides" << (sets.empty() ? "" : ", first " + sets[0]);
        }
    }
}

TEST_F(Animation, EveryFrameReadBackInPartsIsItsStill) {
    // a frame restores the layer and reads back only where its and the last frame's draws reach:
    // every frame, not only some, must be the still of its runs (an error in the rectangles
    // would show in the frames after it), at odd sizes, with MSAA and a transparent theme
    const std::vector<std::vector<std::string>> variants = {
        {"figure.width=251", "figure.height=163"},
        {"figure.samples=4", "animation.time_scale=0.5"},
        {"figure.theme=transparent"},
    };
    for (const std::vector<std::string>& sets : variants) {
        const scene::Scene s =
            animation::animation_scene(scene::parse_scene(kScene, "a.toml", sets));
        const animation::FramePlan plan = animation::plan_frames(s);
        const auto dir = scratch("animate-every-frame");
        animation::AnimateParams p;
        p.output = dir;
        p.format = animation::AnimationFormat::frames;
        ASSERT_EQ(animation::animate_scene(renderer(), s, p), plan.frames);
        sim::WindowedRecording runs = animation::record_scene(s);
        for (std::int64_t k = 0; k < plan.frames; ++k) {
            const io::Image still = renderer().render(s, runs.until(plan.time(k)));
            const io::Image frame = io::read_png(dir / animation::frame_name(k, plan.frames));
            EXPECT_TRUE(frame == still) << "frame " << k << ", first override " << sets[0];
        }
    }
}

TEST_F(Animation, OpaqueFramesAreStoredAsRgbAndTransparentOnesKeepTheirAlpha) {
    // PNG frames of an opaque theme are written with colour type 2 (RGB), a transparent theme's
    // with 6 (RGBA); both decode to the pixels of the stills
    const auto colour_type = [](const std::filesystem::path& png) {
        std::ifstream in(png, std::ios::binary);
        char header[26] = {};
        in.read(header, sizeof header);
        return std::string(header + 12, 4) == "IHDR" ? static_cast<int>(header[25]) : -1;
    };
    for (const bool transparent : {false, true}) {
        std::vector<std::string> sets;
        if (transparent) sets.push_back("figure.theme=transparent");
        const scene::Scene s =
            animation::animation_scene(scene::parse_scene(kScene, "a.toml", sets));
        const animation::FramePlan plan = animation::plan_frames(s);
        const auto dir = scratch("animate-frames-colour-type");
        animation::AnimateParams p;
        p.output = dir;
        p.format = animation::AnimationFormat::frames;
        ASSERT_EQ(animation::animate_scene(renderer(), s, p), plan.frames);
        sim::WindowedRecording runs = animation::record_scene(s);
        for (std::int64_t k = 0; k < plan.frames; ++k) {
            const auto file = dir / animation::frame_name(k, plan.frames);
            EXPECT_EQ(colour_type(file), transparent ? 6 : 2) << "frame " << k;
            const io::Image still = renderer().render(s, runs.until(plan.time(k)));
            if (k % 7 != 0) continue;
            const io::Image frame = io::read_png(file);
            EXPECT_TRUE(frame == still) << "frame " << k << (transparent ? " transparent" : "");
            EXPECT_EQ(frame.get(0, 0).a, transparent ? 0 : 255);
        }
    }
}

TEST(SceneRecording, HoldTheSamplesOfRunsRecordedAtEveryStepAndCut) {
    for (const char* every : {"sim.every=1", "sim.every=3", "sim.every=7"}) {
        const scene::Scene s = scene::parse_scene(kScene, "a.toml", {every});
        const auto full = figure::simulate_scene(s, true);
        sim::WindowedRecording streamed = animation::record_scene(s);
        for (const double t : {0.0, 0.05, 0.31, 0.7, 0.71, 1.5, 2.3, 9.0}) {
            const auto& a = streamed.until(t);
            const auto b = figure::runs_until(s, full, t);
            ASSERT_EQ(a.size(), b.size());
            for (std::size_t r = 0; r < a.size(); ++r) {
                const sim::Trajectory &x = a[r].trajectory, &y = b[r].trajectory;
                ASSERT_EQ(x.samples(), y.samples()) << every << " t = " << t;
                for (std::size_t smp = 0; smp < x.samples(); ++smp) {
                    EXPECT_EQ(x.step(smp), y.step(smp));
                    EXPECT_EQ(x.q(0, smp), y.q(0, smp)) << every << " t = " << t << " " << smp;
                    EXPECT_EQ(x.v(0, smp), y.v(0, smp));
                }
                EXPECT_EQ(a[r].final_state.q, b[r].final_state.q);
                EXPECT_EQ(a[r].result.nonfinite_step, b[r].result.nonfinite_step);
            }
        }
    }
}

TEST(SceneRecording, RecordOnlyTheSamplesTheFramesShow) {
    // 1 spring (rows padded to a tile of 64), 4 runs: 2 schemes x dt 0.05, 0.02 over 2.3 s
    const scene::Scene s = scene::parse_scene(kScene, "a.toml", {"sim.every=10"});
    sim::WindowedRecording runs = animation::record_scene(s);
    runs.until(2.3);
    // samples at steps 0, 10, 20, ... and the last: 46 steps -> 6 samples, 115 -> 13
    const std::size_t row = 64 * 2 * sizeof(double);
    EXPECT_EQ(runs.recorded_bytes(), 2 * (6 + 13) * row);
}

TEST(SceneRecording, ReleasedSamplesLeaveAWindowWithTheSameValues) {
    const scene::Scene s = scene::parse_scene(kScene, "a.toml", {"sim.every=1", "sim.duration=6"});
    const auto full = figure::simulate_scene(s, true);
    sim::WindowedRecording streamed = animation::record_scene(s);
    std::size_t most_bytes = 0;
    for (double t = 0.1; t <= 6.0; t += 0.1) {
        const auto& a = streamed.until(t);
        const auto b = figure::runs_until(s, full, t);
        for (std::size_t r = 0; r < a.size(); ++r) {
            const sim::Trajectory &x = a[r].trajectory, &y = b[r].trajectory;
            const std::size_t first = std::max<std::size_t>(a[r].first_kept, 1);
            ASSERT_EQ(first + x.samples() - 1, y.samples()) << "t = " << t;
            EXPECT_EQ(x.q(0, 0), y.q(0, 0));  // sample 0 is always held
            for (std::size_t row = 1; row < x.samples(); ++row) {
                ASSERT_EQ(x.q(0, row), y.q(0, first + row - 1)) << "t = " << t << " row " << row;
                ASSERT_EQ(x.v(0, row), y.v(0, first + row - 1));
            }
            if (a[r].first_kept > 0) {
                EXPECT_EQ(a[r].last_step, y.step(y.samples() - 1));
                double dropped = 0;
                for (std::size_t smp = 1; smp < a[r].first_kept; ++smp)
                    dropped = std::max(dropped, std::abs(y.q(0, smp)));
                EXPECT_EQ(a[r].dropped_max_abs_q[0], dropped) << "t = " << t;
            }
            EXPECT_EQ(a[r].final_state.q, b[r].final_state.q);
        }
        // keep the last 0.5 s of every run
        std::vector<std::size_t> need;
        for (const sim::BatchRun& r : b)
            need.push_back(r.trajectory.samples() -
                           std::min<std::size_t>(r.trajectory.samples(),
                                                 static_cast<std::size_t>(0.5 / r.spec.dt)));
        streamed.release(need);
        most_bytes = std::max(most_bytes, streamed.recorded_bytes());
    }
    // 6 s at dt 0.02 and 0.05 for 2 schemes: 2 x (301 + 121) rows of 64 springs x 2 doubles in
    // all; a window of 0.5 s is 25 or 10 rows, held at most about twice over
    const std::size_t row = 64 * 2 * sizeof(double);
    EXPECT_LE(most_bytes, 2 * (2 * 25 + 2 * 10 + 4) * row);
    EXPECT_GE(streamed.until(6.0)[0].first_kept, 121u - 2 * 11);  // 121 samples at dt 0.05
}

TEST(AnimationFigure, FramesReadOnlyTheSamplesTheirPictureNeeds) {
    const auto needed = [](const std::vector<std::string>& sets, double t, int layer) {
        const scene::Scene s =
            animation::animation_scene(scene::parse_scene(kScene, "a.toml", sets));
        return figure::samples_needed_from(
            s, figure::runs_until(s, figure::simulate_scene(s, true), t), layer);
    };
    // growing orbits (forward Euler at dt 0.05, every 3rd step): the pieces not in the layer,
    // once the exact orbit under them is whole (one period, 2 pi / 10 s here)
    const std::vector<std::size_t> grown = needed({"sim.duration=6"}, 5.0, 10);
    ASSERT_EQ(grown.size(), 4u);  // 2 schemes x dt 0.05, 0.02
    // piece 10 starts at frame 40, t = 4.0 s: step 80 at dt 0.05, sample 80 / 3
    EXPECT_EQ(grown[0], 26u);
    EXPECT_EQ(needed({"sim.duration=6"}, 0.5, 1), std::vector<std::size_t>(4, 0));   // < 1 period
    EXPECT_EQ(needed({"sim.duration=6"}, 5.0, -1), std::vector<std::size_t>(4, 0));  // no layer
    // a trail: the samples of its last 0.4 s and the one before (every 3rd step of 0.05 s)
    const std::vector<std::size_t> trail =
        needed({"sim.duration=6", "animation.trail=0.4"}, 5.0, -1);
    EXPECT_EQ(trail[0], 30u);  // sample 30 at 4.5 s, its successor at 4.65 s is 0.35 s old
    // the whole history: a time panel, arrows, a damped exact orbit under growing pieces
    for (const char* more :
         {"panel[0].kind=\"energy\"", "panel[0].overlays=[\"arrows\"]", "model.c=0.1"}) {
        EXPECT_EQ(needed({"sim.duration=6", more}, 5.0, 10), std::vector<std::size_t>(4, 0))
            << more;
    }
}

TEST_F(Animation, GrowingEnergyCurvesDropTheirOldSamplesAndMatchRenders) {
    // a phase panel and an energy panel with fixed axes: both curves grow in pieces
    constexpr const char* kTwo = R"(
[figure]
width = 320
height = 160
[sim]
schemes = ["forward-euler", "symplectic-euler"]
dt = 0.02
duration = 8
[[panel]]
kind = "phase"
overlays = ["exact"]
[[panel]]
kind = "energy"
x_limits = [0, 8]
y_limits = [0, 3]
[animation]
fps = 10
)";
    const scene::Scene s = animation::animation_scene(scene::parse_scene(kTwo, "e.toml"));
    const animation::FramePlan plan = animation::plan_frames(s);
    ASSERT_EQ(plan.frames, 81);
    // late in the run, with 60 pieces in the layer, the energy curves read only what follows
    const auto cut = figure::runs_until(s, figure::simulate_scene(s, true), plan.time(79));
    const std::vector<std::size_t> need = figure::samples_needed_from(s, cut, 19);
    ASSERT_EQ(need.size(), 2u);
    EXPECT_EQ(need[0], 380u);  // piece 19 starts at frame 76, t = 7.6 s, step 380 at dt 0.02
    EXPECT_EQ(figure::samples_needed_from(s, cut, -1), std::vector<std::size_t>(2, 0));
    // an exact energy curve (over the run so far) is drawn under the pieces: the whole history
    const scene::Scene with_exact = animation::animation_scene(
        scene::parse_scene(kTwo, "e.toml", {"panel[1].overlays=[\"exact\"]"}));
    EXPECT_EQ(figure::samples_needed_from(with_exact, cut, 19), std::vector<std::size_t>(2, 0));
    const auto dir = scratch("animate-energy-pieces");
    animation::AnimateParams p;
    p.output = dir;
    p.format = animation::AnimationFormat::frames;
    ASSERT_EQ(animation::animate_scene(renderer(), s, p), plan.frames);
    io::Image previous;
    for (const std::int64_t k : {3, 40, 80}) {
        const io::Image frame = io::read_png(dir / animation::frame_name(k, plan.frames));
        const io::Image still = renderer().render(
            scene::parse_scene(kTwo, "e.toml", {"sim.duration=" + exact(plan.time(k))}));
        EXPECT_TRUE(frame == still) << "frame " << k;
        EXPECT_FALSE(frame == previous);
        previous = frame;
    }
}

TEST_F(Animation, LongAnimationsMatchRendersAfterTheirOldSamplesAreDropped) {
    for (const std::vector<std::string>& sets :
         {std::vector<std::string>{"sim.duration=8", "sim.every=1"},
          std::vector<std::string>{"sim.duration=8", "animation.trail=0.6"}}) {
        const scene::Scene s =
            animation::animation_scene(scene::parse_scene(kScene, "a.toml", sets));
        const animation::FramePlan plan = animation::plan_frames(s);
        ASSERT_EQ(plan.frames, 81);
        const auto dir = scratch("animate-dropped");
        animation::AnimateParams p;
        p.output = dir;
        p.format = animation::AnimationFormat::frames;
        ASSERT_EQ(animation::animate_scene(renderer(), s, p), plan.frames);
        for (const std::int64_t k : {30, 55, 80}) {
            const io::Image frame = io::read_png(dir / animation::frame_name(k, plan.frames));
            std::vector<std::string> still_sets = sets;
            still_sets.push_back("sim.duration=" + exact(plan.time(k)));
            const io::Image still =
                renderer().render(scene::parse_scene(kScene, "a.toml", still_sets));
            EXPECT_TRUE(frame == still) << "frame " << k << " with " << sets.back();
        }
        // a shard goes through the frames before it the same way: the same bytes
        const auto shard = scratch("animate-dropped-shard");
        p.output = shard;
        p.first = 55, p.last = 80;
        ASSERT_EQ(animation::animate_scene(renderer(), s, p), 26);
        for (const std::int64_t k : {55, 56, 80}) {
            const std::string name = animation::frame_name(k, plan.frames);
            EXPECT_TRUE(io::read_png(shard / name) == io::read_png(dir / name))
                << "frame " << k << " with " << sets.back();
        }
        EXPECT_FALSE(std::filesystem::exists(shard / animation::frame_name(54, plan.frames)));
    }
}

TEST_F(Animation, AutoEnergyLimitsComeFromTheWholeRunAndStayPut) {
    // forward Euler multiplies the energy by exactly 1 + dt^2 k / m per step
    const scene::Scene s = animation::with_energy_limits(animation::animation_scene(
        scene::parse_scene("[sim]\nschemes = [\"forward-euler\"]\ndt = 0.01\nduration = 1\n"
                           "[[panel]]\nkind = \"energy\"\n[animation]\nfps = 10\n",
                           "e.toml")));
    ASSERT_TRUE(s.panels[0].y_limits);
    const double hi = std::pow(1 + 0.01 * 0.01 * 100, 100);  // 2.70 after 100 steps
    EXPECT_NEAR((*s.panels[0].y_limits)[1], hi * 1.05, 1e-9 * hi);
    EXPECT_EQ((*s.panels[0].y_limits)[0], 0);
    sim::WindowedRecording runs = animation::record_scene(s);
    std::vector<std::pair<double, double>> limits;
    for (const double t : {0.1, 0.5, 1.0}) {
        renderer().render(s, runs.until(t));
        limits.push_back(renderer().last_layout().panels.at(0).y);
    }
    EXPECT_EQ(limits[0], limits[1]);
    EXPECT_EQ(limits[0], limits[2]);
    // a run that grows past 3 E_0 is clipped there, as in a still
    const scene::Scene big = animation::with_energy_limits(
        scene::parse_scene("[sim]\nschemes = [\"forward-euler\"]\ndt = 0.05\nduration = 5\n"
                           "[[panel]]\nkind = \"energy\"\n",
                           "e.toml"));
    EXPECT_NEAR((*big.panels[0].y_limits)[1], 3 * 1.05, 1e-12);
}

TEST_F(Animation, CutRunsHoldTheSamplesOfAShorterRun) {
    const scene::Scene s = scene::parse_scene(kScene, "a.toml");
    const auto full = figure::simulate_scene(s, true);
    const auto cut = figure::runs_until(s, full, 0.7);
    const auto direct =
        figure::simulate_scene(scene::parse_scene(kScene, "a.toml", {"sim.duration=0.7"}));
    ASSERT_EQ(cut.size(), direct.size());
    for (std::size_t r = 0; r < cut.size(); ++r) {
        const sim::Trajectory &a = cut[r].trajectory, &b = direct[r].trajectory;
        ASSERT_EQ(a.samples(), b.samples());
        for (std::size_t smp = 0; smp < a.samples(); ++smp) {
            EXPECT_EQ(a.step(smp), b.step(smp));
            EXPECT_EQ(a.q(0, smp), b.q(0, smp));
            EXPECT_EQ(a.v(0, smp), b.v(0, smp));
        }
        EXPECT_EQ(cut[r].final_state.q, direct[r].final_state.q);
    }
}

TEST(AnimationFigure, TrailMarkersAndLabelShowTheCurrentState) {
    const scene::Scene s =
        scene::parse_scene(kScene, "a.toml", {"animation.trail=0.5", "sim.dt=0.02", "sim.every=1"});
    const auto runs = figure::runs_until(s, figure::simulate_scene(s, true), 2.0);
    const figure::SceneFigure fig = figure::build_scene_figure(s, runs);
    ASSERT_EQ(fig.figure.panels.size(), 2u);
    const plot::Panel& p = fig.figure.panels[0];  // forward Euler
    const plot::Series* orbit = nullptr;
    for (const auto& ser : p.series)
        if (!ser.colors.empty()) orbit = &ser;
    ASSERT_NE(orbit, nullptr);
    // samples of the last 0.5 s (t = 1.5 ... 2.0, 26 of them) and one before, faded to zero
    EXPECT_EQ(orbit->points.size(), 27u);
    ASSERT_EQ(orbit->colors.size(), orbit->points.size());
    const plot::Color col = figure::scheme_color("forward-euler");
    EXPECT_NEAR(orbit->colors.back().r, col.r, 1e-6);
    EXPECT_NEAR(orbit->colors.back().g, col.g, 1e-6);
    const plot::Theme theme = plot::make_theme("light");
    const plot::Color bg = theme.panel.a > 0 ? theme.panel : theme.background;
    EXPECT_NEAR(orbit->colors.front().r, bg.r, 1e-6);
    // the current state marked, the time written
    const sim::Trajectory& t = runs[0].trajectory;
    bool marked = false;
    for (const auto& mk : p.markers)
        for (const auto& pt : mk.points)
            marked |= pt.x == t.q(0, t.samples() - 1) && pt.y == t.v(0, t.samples() - 1);
    EXPECT_TRUE(marked);
    bool labelled = false;
    for (const auto& n : p.notes) labelled |= n.text == "t = 2.00 s";
    EXPECT_TRUE(labelled);
    // without the table: none of it
    const scene::Scene still = scene::parse_scene(kScene, "a.toml", {"sim.dt=0.02"});
    scene::Scene plain = still;
    plain.animation.reset();
    const figure::SceneFigure f2 = figure::build_scene_figure(plain, figure::simulate_scene(plain));
    for (const auto& ser : f2.figure.panels[0].series) EXPECT_TRUE(ser.colors.empty());
    for (const auto& n : f2.figure.panels[0].notes) EXPECT_NE(n.text.substr(0, 4), "t = ");
}

TEST(AnimationScene, TimeAxesAreFixedToTheWholeRun) {
    const scene::Scene s = animation::animation_scene(scene::parse_scene(
        "[sim]\ndt = 0.01\nduration = 3\n[[panel]]\nkind = \"energy\"\n[[panel]]\nkind = "
        "\"phase\"\n",
        "a.toml"));
    ASSERT_TRUE(s.animation);  // defaults when the file has no [animation]
    EXPECT_EQ(s.panels[0].x_limits, (std::array<double, 2>{0, 3}));
    EXPECT_FALSE(s.panels[1].x_limits);
}

}  // namespace
}  // namespace phasespace

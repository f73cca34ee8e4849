// Streamed density panels (figure::DensityStream): a scene whose runs only density panels read
// is stepped without a trajectory and binned while it steps. Its figures and animation frames
// have the bytes the recorded runs give (every scheme, a general force law, density = "time",
// any thread count); its counts sum to the states inside the panel, counted independently
// from the recorded runs; a slice of the springs bins what the recorded slice bins; a stop
// request ends the steps between tiles.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <csignal>

#include "core/stop.h"
#include "figure/density_stream.h"
#include "figure_fixture.h"
#include "plot/figure.h"

namespace phasespace {
namespace {

class DensityStreamSuite : public test::FigureSuite {};

/// The lecture scene, small: 3000 springs in a 1200 x 420 figure.
scene::Scene lecture(std::vector<std::string> sets = {}) {
    sets.insert(sets.begin(), {"initial.n=3000", "figure.width=1200", "figure.height=420"});
    return scene::load_scene(test::scene_file("phase-area-density.toml"), sets);
}

bool same_pixels(const io::Image& a, const io::Image& b) {
    return a.width() == b.width() && a.height() == b.height() &&
           std::equal(a.bytes().begin(), a.bytes().end(), b.bytes().begin());
}

/// The image of `s` drawn from runs recorded with every sample (not streamed).
io::Image recorded(figure::SceneRenderer& r, const scene::Scene& s) {
    return r.render(s, figure::simulate_scene(s));
}

/// The streamed figure of `s` at its end, with the stream's counts.
figure::SceneFigure streamed(figure::SceneRenderer& r, const scene::Scene& s) {
    render::Canvas& canvas = r.canvas_for(s);
    return figure::streamed_scene_figure(s, canvas.font(), canvas.scale());
}

TEST_F(DensityStreamSuite, OnlyScenesWhoseRunsOnlyDensityPanelsReadStream) {
    EXPECT_TRUE(figure::density_streams(lecture()));
    EXPECT_FALSE(figure::density_streams(scene::load_scene(test::scene_file("phase-area.toml"))));
    const std::string head =
        "[initial]\nkind = \"disk\"\nn = 50\nq0 = 1\nv0 = 0\nradius = 0.25\n"
        "[sim]\nschemes = [\"forward-euler\"]\ndt = 0.02\nsteps = 10\n"
        "[[panel]]\nkind = \"phase\"\ndraw = \"density\"\n";
    const auto parse = [](const std::string& text) { return scene::parse_scene(text, "t.toml"); };
    EXPECT_TRUE(figure::density_streams(parse(head)));
    // beside lines, or an energy panel, of the same runs: recorded
    EXPECT_FALSE(figure::density_streams(parse(head + "[[panel]]\nkind = \"phase\"\n")));
    EXPECT_FALSE(figure::density_streams(parse(head + "[[panel]]\nkind = \"energy\"\n")));
    // a still's window fitted to every sample: recorded; with both limits, or animated: streamed
    EXPECT_FALSE(figure::density_streams(parse(head + "window = \"orbits\"\n")));
    EXPECT_TRUE(figure::density_streams(
        parse(head + "window = \"orbits\"\nx_limits = [0, 2]\ny_limits = [-1, 1]\n")));
    EXPECT_TRUE(figure::density_streams(
        parse(head + "window = \"orbits\"\n[animation]\nfps = 10\nframes = 3\n")));
}

TEST_F(DensityStreamSuite, AStreamedStillHasTheRecordedRunsBytesWhateverTheThreads) {
    for (const std::vector<std::string>& sets : std::vector<std::vector<std::string>>{
             {},
             {"panel.0.density=\"time\"", "sim.every=4"},
             // a general force law (sim::resume between the visits)
             {"model.force=\"duffing\"", "model.params={beta=1}", "panel.0.density=\"time\""},
             // forward Euler diverges: the note's step is sim::run's
             {"sim.dt=0.3", "sim.duration=12", "panel.0.overlays=[\"divergence\"]"}}) {
        const scene::Scene s = lecture(sets);
        ASSERT_TRUE(figure::density_streams(s));
        const io::Image want = recorded(renderer(), s);
        for (const int threads : {1, 2, 3}) {
            std::vector<std::string> t = sets;
            t.push_back("sim.threads=" + std::to_string(threads));
            const io::Image got = renderer().render(lecture(t));  // streams
            EXPECT_TRUE(same_pixels(got, want)) << testing::PrintToString(sets) << threads;
        }
    }
}

TEST_F(DensityStreamSuite, StreamedFramesHaveTheRecordedFramesBytes) {
    for (const char* density : {"states", "time"}) {
        const scene::Scene s =
            lecture({"sim.every=4", std::string("panel.0.density=\"") + density + "\"",
                     "panel.0.overlays=[\"area\", \"divergence\"]"});
        scene::Scene animated = s;
        animated.animation = scene::Animation{};
        const std::vector<sim::BatchRun> every_step = figure::simulate_scene(animated, true);
        figure::DensityStream stream(animated);
        render::Canvas& canvas = renderer().canvas_for(animated);
        stream.bin_for(canvas.font(), canvas.scale());
        // frames between samples, on them, a repeated time and the end (30 steps)
        for (const double t : {0.0, 0.05, 0.08, 0.08, 0.31, 0.6, 0.9}) {
            figure::SceneFigure fig = figure::build_scene_figure(animated, stream.until(t));
            stream.put_counts(fig.figure);
            const io::Image got = renderer().render_figure(animated, fig.figure);
            const io::Image want =
                renderer().render(animated, figure::runs_until(animated, every_step, t));
            EXPECT_TRUE(same_pixels(got, want)) << density << " t = " << t;
        }
    }
}

TEST_F(DensityStreamSuite, CountsSumToTheFinalStatesInsideThePanel) {
    const scene::Scene s = lecture();
    const figure::SceneFigure fig = streamed(renderer(), s);
    (void)renderer().render_figure(s, fig.figure);
    const plot::FigureLayout layout = renderer().last_layout();
    const std::vector<sim::BatchRun> runs = figure::simulate_scene(s);
    ASSERT_EQ(fig.figure.panels.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
        const plot::Panel& p = fig.figure.panels[i];
        ASSERT_TRUE(p.density && p.density->counts);
        EXPECT_TRUE(p.density->points.empty());  // nothing stored per spring
        // independently: the final states inside the window by more than a pixel, and none
        // within a pixel of its edges
        const plot::PanelGeometry& g = layout.panels[i];
        const auto [inside, edge] = test::count_in_window(g, runs[i].final_state);
        ASSERT_EQ(edge, 0u) << i;
        const plot::DensityGrid& grid = *p.density->counts;
        std::uint64_t sum = 0;
        for (const std::uint32_t c : grid.counts) sum += c;
        EXPECT_EQ(sum, inside) << i;
        EXPECT_EQ(grid.total, inside) << i;
        EXPECT_GT(inside, 2800u) << i;
    }
}

TEST_F(DensityStreamSuite, ATimeDensityHoldsEverySampleOfEverySpringInsideThePanel) {
    // 30 steps sampled every 4th: steps 0, 4, ..., 28 and 30, 9 samples
    const scene::Scene s = lecture({"panel.0.density=\"time\"", "sim.every=4"});
    const figure::SceneFigure fig = streamed(renderer(), s);
    (void)renderer().render_figure(s, fig.figure);
    const plot::FigureLayout layout = renderer().last_layout();
    const std::vector<sim::BatchRun> runs = figure::simulate_scene(s);
    for (std::size_t i = 0; i < 3; ++i) {
        const sim::Trajectory& t = runs[i].trajectory;
        ASSERT_EQ(t.samples(), 9u);
        // independently, in output pixels: the bins are the pixels [X0, X1) x [Y0, Y1) whose
        // centres lie in the plot rectangle; none may lie within a millionth of their edges
        const plot::PanelGeometry& g = layout.panels[i];
        const double X0 = std::ceil(g.min.x - 0.5), X1 = std::ceil(g.max.x - 0.5);
        const double Y0 = std::ceil(g.min.y - 0.5), Y1 = std::ceil(g.max.y - 0.5);
        const double w = g.max.x - g.min.x, h = g.max.y - g.min.y, eps = 1e-6;
        std::uint64_t inside = 0, edge = 0;
        for (std::size_t smp = 0; smp < t.samples(); ++smp)
            for (std::size_t k = 0; k < t.springs(); ++k) {
                const double x = g.min.x + (t.q(k, smp) - g.x.first) / (g.x.second - g.x.first) * w;
                const double y = g.max.y - (t.v(k, smp) - g.y.first) / (g.y.second - g.y.first) * h;
                const bool in = x > X0 + eps && x < X1 - eps && y > Y0 + eps && y < Y1 - eps;
                const bool out = x < X0 - eps || x > X1 + eps || y < Y0 - eps || y > Y1 + eps;
                inside += in;
                edge += !in && !out;
            }
        ASSERT_EQ(edge, 0u) << i;
        const plot::DensityGrid& grid = *fig.figure.panels[i].density->counts;
        std::uint64_t sum = 0;
        for (const std::uint32_t c : grid.counts) sum += c;
        EXPECT_EQ(sum, inside) << i;
        EXPECT_GT(inside, 3000u) << i;  // forward Euler carries many out
    }
}

TEST_F(DensityStreamSuite, ASliceOfTheSpringsBinsWhatTheRecordedSliceBins) {
    // a shard's counts (render --springs A:B --density-counts): springs 700 to 2299 streamed
    // have the bins the same springs recorded put in the same layout
    for (const char* density : {"states", "time"}) {
        const scene::Scene s =
            lecture({"sim.every=4", std::string("panel.0.density=\"") + density + "\"",
                     "panel.0.x_limits=[-2, 3]", "panel.0.y_limits=[-40, 40]"});
        std::vector<sim::BatchRun> runs;
        figure::simulate_scene(
            s, runs, {.every_step = false, .stop = {}, .first_spring = 700, .end_spring = 2300});
        ASSERT_EQ(runs[0].final_state.size(), 1600u);
        const figure::SceneFigure recorded_fig = figure::build_scene_figure(s, runs);
        (void)renderer().render(s, runs);
        const plot::FigureLayout layout = renderer().last_layout();
        render::Canvas& canvas = renderer().canvas_for(s);
        figure::StreamOptions o;
        o.first_spring = 700, o.end_spring = 2300;
        const figure::StreamedStill still =
            figure::stream_still(s, canvas.font(), canvas.scale(), o);
        ASSERT_EQ(still.stream->runs()[0].final_state.size(), 1600u);
        for (std::size_t i = 0; i < 3; ++i) {
            const plot::DensityGrid want = plot::bin_density(*recorded_fig.figure.panels[i].density,
                                                             layout.panels[i], canvas.scale());
            const plot::DensityGrid& got = *still.figure.figure.panels[i].density->counts;
            EXPECT_EQ(got.width, want.width) << density << i;
            EXPECT_EQ(got.height, want.height) << density << i;
            EXPECT_EQ(got.counts, want.counts) << density << i;
            EXPECT_GT(got.total, 1000u) << density << i;
        }
    }
}

TEST_F(DensityStreamSuite, AStopRequestedEndsTheStepsBetweenTilesAndThrowsInterrupted) {
    // the flag a SIGINT handler sets, set before the steps: until() steps no tile of any run
    // (linear law: the tile stepper; a general law: sim::resume) and throws what was undone
    for (const std::vector<std::string>& sets : std::vector<std::vector<std::string>>{
             {}, {"model.force=\"duffing\"", "model.params={beta=1}"}}) {
        const scene::Scene s = lecture(sets);
        volatile std::sig_atomic_t flag = 0;
        figure::StreamOptions o;
        o.stop = core::StopToken(&flag);
        o.undone = "frames/ was not written";
        figure::DensityStream stream(s, o);
        render::Canvas& canvas = renderer().canvas_for(s);
        stream.bin_for(canvas.font(), canvas.scale());
        (void)stream.until(0.1);  // not asked to stop: steps
        const std::vector<double> q5 = stream.runs()[0].final_state.q;
        flag = SIGINT;
        try {
            (void)stream.until(0.5);
            ADD_FAILURE() << "no Interrupted";
        } catch (const core::Interrupted& e) {
            EXPECT_EQ(e.signal(), SIGINT);
            EXPECT_EQ(std::string(e.what()), "interrupted by SIGINT; frames/ was not written");
            EXPECT_EQ(e.exit_code(), 130);
        }
        EXPECT_EQ(stream.runs()[0].final_state.q, q5);  // the first run: no tile stepped
    }
}

}  // namespace
}  // namespace phasespace

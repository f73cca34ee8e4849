// `render --density-counts` in-process (app::write_density_counts): its streamed counts file has
// the bytes the recorded runs' counts give (the whole ensemble and a slice of it), and a stop
// request during its steps writes nothing.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/density_counts.h"
#include "core/stop.h"
#include "figure/render.h"
#include "figure/runs.h"
#include "figure/scene_figure.h"
#include "io/npy.h"
#include "plot/figure.h"
#include "scene/scene.h"

namespace phasespace {
namespace {

/// 3000 springs, two schemes as density panels with the fixed window a shard needs.
constexpr const char* kShardable = R"(
[figure]
width = 900
height = 300
[initial]
kind = "disk"
n = 3000
q0 = 1
v0 = 0
radius = 0.8
[model]
k = 9
[sim]
schemes = ["symplectic-euler", "rk4"]
dt = 0.04
duration = 1.2
[[panel]]
kind = "phase"
repeat = "scheme"
draw = "density"
x_limits = [-2.5, 2.5]
y_limits = [-8, 8]
)";

std::string read_text(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::filesystem::path scratch() {
    const auto dir = std::filesystem::path(PHASESPACE_BINARY_DIR) / "test-scratch" /
                     ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

/// The counts file of springs [first, end) as the recorded path made it: the runs simulated
/// with their trajectories, the figure built of them and its density panels binned in its
/// layout, packed as a structured NPY of '<u4' counts.
std::string recorded_counts(figure::SceneRenderer& renderer, const scene::Scene& s,
                            std::size_t first, std::size_t end) {
    std::vector<sim::BatchRun> runs;
    figure::simulate_scene(
        s, runs, {.every_step = false, .stop = {}, .first_spring = first, .end_spring = end});
    const figure::SceneFigure fig = figure::build_scene_figure(s, runs);
    render::Canvas& canvas = renderer.canvas_for(s);
    const plot::FigureLayout layout = plot::layout_figure(
        fig.figure, figure::scene_theme(s), canvas.font(), s.figure.width, s.figure.height);
    std::vector<std::uint32_t> counts;
    for (std::size_t i = 0; i < fig.figure.panels.size(); ++i) {
        const plot::DensityGrid g =
            plot::bin_density(*fig.figure.panels[i].density, layout.panels[i], canvas.scale());
        counts.insert(counts.end(), g.counts.begin(), g.counts.end());
    }
    std::string bytes = io::npy_header({{"count", "<u4"}}, counts.size());
    for (const std::uint32_t c : counts)
        for (int b = 0; b < 4; ++b) bytes.push_back(static_cast<char>((c >> (8 * b)) & 0xff));
    return bytes;
}

class DensityCounts : public ::testing::Test {
  protected:
    static void SetUpTestSuite() { renderer_ = new figure::SceneRenderer(render::Backend::auto_); }
    static void TearDownTestSuite() {
        delete renderer_;
        renderer_ = nullptr;
    }
    inline static figure::SceneRenderer* renderer_ = nullptr;
};

TEST_F(DensityCounts, StreamedCountsHaveTheRecordedCountsBytesWholeAndSliced) {
    const scene::Scene s = scene::parse_scene(kShardable, "shard.toml");
    ASSERT_TRUE(figure::density_streams(s));
    const auto dir = scratch();
    const struct {
        const char* springs;
        std::size_t first, end;
    } cases[] = {
        {"", 0, 3000}, {"0:1000", 0, 1000}, {"1000:2999", 1000, 2999}, {"2999:", 2999, 3000}};
    std::string whole;
    for (const auto& c : cases) {
        const auto out = dir / (std::string("counts_") + std::to_string(c.first) + ".npy");
        app::write_density_counts(*renderer_, s, c.springs, out);
        const std::string got = read_text(out);
        EXPECT_EQ(got, recorded_counts(*renderer_, s, c.first, c.end)) << c.springs;
        // every spring of the slice inside the window, in both panels
        const io::NpyHeader h = io::npy_parse_header(got, out);
        std::uint64_t sum = 0;
        for (std::size_t i = h.header_bytes; i + 4 <= got.size(); i += 4) {
            const auto* b = reinterpret_cast<const unsigned char*>(got.data() + i);
            sum += b[0] | (b[1] << 8) | (b[2] << 16) | (std::uint64_t{b[3]} << 24);
        }
        EXPECT_EQ(sum, 2 * (c.end - c.first)) << c.springs;
    }
}

TEST_F(DensityCounts, AStopRequestedWhileTheSpringsStepWritesNothing) {
    const scene::Scene s = scene::parse_scene(kShardable, "shard.toml");
    const auto dir = scratch();
    volatile std::sig_atomic_t flag = SIGINT;  // as StopSignals' handler sets it
    const auto out = dir / "counts.npy";
    try {
        app::write_density_counts(*renderer_, s, "10:2000", out, core::StopToken(&flag));
        ADD_FAILURE() << "no Interrupted";
    } catch (const core::Interrupted& e) {
        EXPECT_EQ(e.exit_code(), 130);
        EXPECT_EQ(std::string(e.what()),
                  "interrupted by SIGINT; " + out.string() + " was not written");
    }
    EXPECT_TRUE(std::filesystem::is_empty(dir));
}

}  // namespace
}  // namespace phasespace

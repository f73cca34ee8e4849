// Text placement on every lecture figure and every frame of every lecture animation: no text
// box overlaps another (a legend's or a note's entries sit on their own box), none leaves the
// image, and a legend hides few data points.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "animation/animate.h"
#include "animation/frame_plan.h"
#include "figure/render.h"
#include "figure/runs.h"
#include "figure/scene_figure.h"
#include "plot/figure.h"
#include "scene/scene.h"

namespace phasespace {
namespace {

/// The most of a panel's data points (curves sampled every 2 px, and markers; not reference
/// lines) a legend may cover: 2 %. The legend goes to the corner that hides least, and below
/// the axes where every corner hides more than plot::kLegendInsideShare (1 %): the RK4
/// stability panel (4.2 % in its best corner) and the lecture's-five convergence panel
/// (3.4 %). The tests print the worst.
constexpr double kLegendShare = 0.02;

const char* kind_name(plot::LaidText::Kind k) {
    switch (k) {
        case plot::LaidText::Kind::title:
            return "title";
        case plot::LaidText::Kind::subtitle:
            return "subtitle";
        case plot::LaidText::Kind::panel_title:
            return "panel title";
        case plot::LaidText::Kind::axis_label:
            return "axis label";
        case plot::LaidText::Kind::tick_label:
            return "tick label";
        case plot::LaidText::Kind::note:
            return "note";
        case plot::LaidText::Kind::legend:
            return "legend";
    }
    return "?";
}

std::string describe(const plot::LaidText& t) {
    char buf[96];
    std::snprintf(buf, sizeof buf, " (panel %d, [%.1f, %.1f] x [%.1f, %.1f])", t.panel, t.box.min.x,
                  t.box.max.x, t.box.min.y, t.box.max.y);
    return std::string(kind_name(t.kind)) + " '" + t.text + "'" + buf;
}

/// Overlap of two boxes by more than a quarter pixel each way.
bool overlap(const text::TextBox& a, const text::TextBox& b) {
    constexpr float e = 0.25f;
    return a.min.x + e < b.max.x && b.min.x + e < a.max.x && a.min.y + e < b.max.y &&
           b.min.y + e < a.max.y;
}

struct Checked {
    int figures = 0, texts = 0;
    double worst_legend_share = 0;
    std::string worst_legend;
};

/// Checks one drawn figure; `what` names it in failures.
void check(const plot::Figure& fig, const plot::FigureLayout& layout, int width, int height,
           const std::string& what, Checked& c) {
    ++c.figures;
    const std::vector<plot::LaidText>& texts = layout.texts;
    c.texts += static_cast<int>(texts.size());
    for (std::size_t i = 0; i < texts.size(); ++i) {
        const text::TextBox& b = texts[i].box;
        EXPECT_TRUE(b.min.x >= -0.5f && b.min.y >= -0.5f && b.max.x <= width + 0.5f &&
                    b.max.y <= height + 0.5f)
            << what << ": " << describe(texts[i]) << " leaves the " << width << " x " << height
            << " image";
        for (std::size_t j = i + 1; j < texts.size(); ++j) {
            if (texts[i].group == texts[j].group) continue;
            EXPECT_FALSE(overlap(b, texts[j].box))
                << what << ": " << describe(texts[i]) << " overlaps " << describe(texts[j]);
        }
    }
    // legends: the share of the panel's data points (curve vertices and markers inside the plot)
    // under the legend's box
    for (const plot::LaidText& t : texts) {
        if (t.kind != plot::LaidText::Kind::legend || !t.text.empty()) continue;
        const plot::Panel& p = fig.panels.at(static_cast<std::size_t>(t.panel));
        const plot::PanelGeometry& g = layout.panels.at(static_cast<std::size_t>(t.panel));
        std::size_t inside = 0, under = 0;
        const auto take = [&](glm::vec2 px) {
            if (!(px.x >= g.min.x && px.x <= g.max.x && px.y >= g.min.y && px.y <= g.max.y)) return;
            ++inside;
            under += px.x >= t.box.min.x && px.x <= t.box.max.x && px.y >= t.box.min.y &&
                     px.y <= t.box.max.y;
        };
        // curves sampled every 2 px or closer along each segment, so that a line through the
        // legend counts however far apart its vertices are
        for (const plot::Series& s : p.series) {
            if (s.guide) continue;  // reference lines (axes through the origin) are not data
            for (std::size_t k = 0; k + 1 < s.points.size(); ++k) {
                const glm::vec2 a = g.to_pixel(s.points[k]), b = g.to_pixel(s.points[k + 1]);
                if (!std::isfinite(a.x + a.y + b.x + b.y)) continue;
                const float len = std::hypot(b.x - a.x, b.y - a.y);
                const int n = std::clamp(static_cast<int>(len / 2), 1, 4000);
                for (int j = 0; j < n; ++j) take(a + (static_cast<float>(j) / n) * (b - a));
            }
        }
        for (const plot::Markers& m : p.markers)
            for (const glm::dvec2 q : m.points) take(g.to_pixel(q));
        if (inside == 0) continue;
        const double share = static_cast<double>(under) / static_cast<double>(inside);
        if (share > c.worst_legend_share) {
            c.worst_legend_share = share;
            c.worst_legend = what + ", panel " + std::to_string(t.panel);
        }
        EXPECT_LE(share, kLegendShare) << what << ": the legend of panel " << t.panel << " covers "
                                       << under << " of " << inside << " data points";
    }
}

class TextLayout : public ::testing::Test {
  protected:
    static void SetUpTestSuite() { renderer_ = new figure::SceneRenderer(render::Backend::auto_); }
    static void TearDownTestSuite() {
        delete renderer_;
        renderer_ = nullptr;
    }
    static figure::SceneRenderer* renderer_;
};
figure::SceneRenderer* TextLayout::renderer_ = nullptr;

/// The million-spring density scenes at 2000 springs: the same texts, a five-hundredth of the
/// stepping (the density's counts do not move a text); the animation's 121 frames as 31.
std::vector<std::string> small_density(const std::filesystem::path& file) {
    const std::string name = file.filename().string();
    if (name.find("-density") == std::string::npos) return {};
    if (name.find("-animation") == std::string::npos) return {"initial.n=2000"};
    return {"initial.n=2000", "animation.frames=31"};
}

std::vector<std::filesystem::path> lecture_scenes(bool animations) {
    std::vector<std::filesystem::path> out;
    for (const auto& e :
         std::filesystem::directory_iterator(PHASESPACE_SOURCE_DIR "/assets/scenes")) {
        const std::string name = e.path().filename().string();
        if (e.path().extension() != ".toml") continue;
        const bool animation = name.find("-animation.toml") != std::string::npos;
        if (animation == animations) out.push_back(e.path());
    }
    std::sort(out.begin(), out.end());
    return out;
}

TEST_F(TextLayout, EveryLectureFigureHasItsTextInTheImageAndApart) {
    Checked c;
    const auto files = lecture_scenes(false);
    ASSERT_GE(files.size(), 9u);
    for (const auto& file : files) {
        const scene::Scene s = scene::load_scene(file, small_density(file));
        const figure::SceneFigure fig = figure::build_scene_figure(s, figure::simulate_scene(s));
        render::Canvas& canvas = renderer_->canvas_for(s);
        const plot::FigureLayout layout = plot::draw_figure(
            fig.figure, figure::scene_theme(s), canvas, s.figure.width, s.figure.height);
        check(fig.figure, layout, s.figure.width, s.figure.height, file.filename().string(), c);
    }
    EXPECT_GT(c.texts, 200);
    std::printf("[ measured ] %d figures, %d texts; the legend covering most data: %.2f %% (%s)\n",
                c.figures, c.texts, 100 * c.worst_legend_share, c.worst_legend.c_str());
}

TEST_F(TextLayout, EveryFrameOfEveryLectureAnimationHasItsTextInTheImageAndApart) {
    Checked c;
    const auto files = lecture_scenes(true);
    ASSERT_GE(files.size(), 3u);
    for (const auto& file : files) {
        const scene::Scene s = animation::with_energy_limits(
            animation::animation_scene(scene::load_scene(file, small_density(file))));
        const animation::FramePlan plan = animation::plan_frames(s);
        const std::vector<sim::BatchRun> full = figure::simulate_scene(s, true);
        render::Canvas& canvas = renderer_->canvas_for(s);
        for (std::int64_t k = 0; k < plan.frames; ++k) {
            const figure::SceneFigure fig =
                figure::build_scene_figure(s, figure::runs_until(s, full, plan.time(k)));
            const plot::FigureLayout layout = plot::draw_figure(
                fig.figure, figure::scene_theme(s), canvas, s.figure.width, s.figure.height);
            check(fig.figure, layout, s.figure.width, s.figure.height,
                  file.filename().string() + " frame " + std::to_string(k + 1), c);
        }
    }
    EXPECT_GT(c.figures, 150);
    std::printf("[ measured ] %d frames, %d texts; the legend covering most data: %.2f %% (%s)\n",
                c.figures, c.texts, 100 * c.worst_legend_share, c.worst_legend.c_str());
}

}  // namespace
}  // namespace phasespace

#pragma once
// What the figure test files share: the lecture scenes' paths, and a suite that renders scenes
// through one SceneRenderer (one GL context for the suite).

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "figure/render.h"
#include "figure/runs.h"
#include "figure/scene_figure.h"
#include "scene/scene.h"

namespace phasespace::test {

inline std::filesystem::path scene_file(const char* name) {
    return std::filesystem::path(PHASESPACE_SOURCE_DIR) / "assets" / "scenes" / name;
}

/// An independent count of the states of `e` in a panel's window: `inside` by more than a
/// pixel (in data units) from its edges, `edge` within a pixel of them (where a bin's edge
/// would decide; a test wants none).
struct WindowCount {
    std::uint64_t inside = 0, edge = 0;
};
inline WindowCount count_in_window(const plot::PanelGeometry& g, const sim::Ensemble& e) {
    const double px_q = (g.x.second - g.x.first) / (g.max.x - g.min.x);
    const double px_v = (g.y.second - g.y.first) / (g.max.y - g.min.y);
    WindowCount n;
    for (std::size_t k = 0; k < e.size(); ++k) {
        const double q = e.q[k], v = e.v[k];
        const bool in = q > g.x.first + px_q && q < g.x.second - px_q && v > g.y.first + px_v &&
                        v < g.y.second - px_v;
        const bool out = q < g.x.first - px_q || q > g.x.second + px_q || v < g.y.first - px_v ||
                         v > g.y.second + px_v;
        n.inside += in;
        n.edge += !in && !out;
    }
    return n;
}

struct Rendered {
    io::Image image;
    plot::FigureLayout layout;
    figure::SceneFigure built;  ///< the built figure, when render_scene was asked for it
};

/// The renderer is made before a suite's first test and released after its last: GL teardown
/// from a static destructor runs after Mesa's own and crashes.
class FigureSuite : public ::testing::Test {
  protected:
    static void SetUpTestSuite() { renderer_ = new figure::SceneRenderer(render::Backend::auto_); }
    static void TearDownTestSuite() {
        delete renderer_;
        renderer_ = nullptr;
    }
    static Rendered render_scene(const char* name, const std::vector<std::string>& sets = {},
                                 bool build = false) {
        const scene::Scene s = scene::load_scene(scene_file(name), sets);
        Rendered r;
        r.image = renderer_->render(s);
        r.layout = renderer_->last_layout();
        if (build) r.built = figure::build_scene_figure(s, figure::simulate_scene(s));
        return r;
    }

    /// The suite's renderer (between SetUpTestSuite and TearDownTestSuite).
    static figure::SceneRenderer& renderer() { return *renderer_; }

  private:
    inline static figure::SceneRenderer* renderer_ = nullptr;
};

}  // namespace phasespace::test

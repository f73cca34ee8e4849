#pragma once
// What the figure test files share: the lecture scenes' paths, and a suite that renders scenes
// through one SceneRenderer (one GL context for the suite).

#include <gtest/gtest.h>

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

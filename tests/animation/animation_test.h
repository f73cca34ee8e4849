#pragma once
// Shared by the animation tests: a small two-scheme scene, scratch folders, and one renderer (GL
// context) per test suite.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "figure/render.h"

namespace phasespace::test {

/// Two schemes, one spring, small: 24 frames at 10 fps over 2.3 s, recorded every 3rd step.
inline constexpr const char* kScene = R"(
[figure]
width = 240
height = 150
[sim]
schemes = ["forward-euler", "symplectic-euler"]
dt = [0.05, 0.02]
duration = 2.3
every = 3
[[panel]]
kind = "phase"
repeat = "scheme"
overlays = ["exact", "start-end"]
[animation]
fps = 10
)";

inline std::filesystem::path scratch(const std::string& name) {
    const auto dir = std::filesystem::path(PHASESPACE_BINARY_DIR) / "test-scratch" / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

/// x with every digit, as a --set value.
inline std::string exact(double x) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    return buf;
}

/// One renderer (GL context) for the suite, released before exit (never a static GL object).
class Animation : public ::testing::Test {
  protected:
    static void SetUpTestSuite() { renderer_ = new figure::SceneRenderer(render::Backend::auto_); }
    static void TearDownTestSuite() {
        delete renderer_;
        renderer_ = nullptr;
    }
    static figure::SceneRenderer& renderer() { return *renderer_; }

  private:
    inline static figure::SceneRenderer* renderer_ = nullptr;
};

}  // namespace phasespace::test

// Canvas layers: a frame drawn over a saved layer has the pixels of one frame drawing the layer's
// draws and its own, and the layer is what was saved, not what was drawn since.
#include <gtest/gtest.h>

#include <glm/vec2.hpp>
#include <vector>

#include "render/canvas.h"

namespace phasespace::render {
namespace {

RenderParams params(int w, int h, int samples) {
    RenderParams p;
    p.width = w, p.height = h, p.samples = samples;
    return p;
}

/// Layer draws: a background, a translucent polyline (depth/stencil passes) and a polygon.
void layer_draws(Canvas& c) {
    c.clear({1, 1, 1, 1});
    const std::vector<glm::vec2> zig = {{3, 5}, {40, 30}, {10, 33}, {50, 4}};
    c.polyline(zig, LineStyle{.width = 5, .color = {0.1f, 0.4f, 0.9f, 0.5f}});
    const std::vector<glm::vec2> tri = {{20, 2}, {60, 20}, {25, 38}};
    c.polygon(tri, {0.9f, 0.2f, 0.1f, 0.6f});
}

/// Frame draws over the layer: more of both kinds, overlapping it.
void frame_draws(Canvas& c) {
    const std::vector<glm::vec2> zag = {{1, 30}, {45, 8}, {61, 37}};
    c.polyline(zag, LineStyle{.width = 4, .color = {0.2f, 0.7f, 0.1f, 0.7f}});
    const std::vector<glm::vec2> quad = {{5, 10}, {30, 12}, {28, 36}, {8, 30}};
    c.polygon(quad, {0.3f, 0.1f, 0.8f, 0.5f});
    c.marker({33, 21}, MarkerStyle{.size = 9, .fill = {0, 0, 0, 1}});
}

TEST(CanvasLayer, AFrameOverALayerEqualsOneFrameOfAllTheDraws) {
    for (const int samples : {1, 4}) {
        Canvas c(params(63, 41, samples));
        layer_draws(c);
        frame_draws(c);
        const io::Image whole = c.render();

        layer_draws(c);
        c.draw();
        c.save_layer();
        ASSERT_TRUE(c.has_layer());
        // something else drawn in between must not leak into the next frame
        c.clear({0, 0, 0, 1});
        c.rect({0, 0}, {63, 41}, {0, 1, 0, 1});
        c.draw();
        for (int round = 0; round < 2; ++round) {
            c.clear({0, 0, 0, 0});
            frame_draws(c);
            c.draw_over_layer();
            io::Image image;
            c.read_into(image);
            EXPECT_TRUE(image == whole) << samples << " samples, round " << round;
        }
        // the layer alone
        c.clear({0, 0, 0, 0});
        c.draw_over_layer();
        io::Image layer_only;
        c.read_into(layer_only);
        layer_draws(c);
        EXPECT_TRUE(layer_only == c.render());
    }
}

TEST(CanvasLayer, DrawsHashTellsFramesApart) {
    Canvas c(params(20, 20, 1));
    layer_draws(c);
    const auto a = c.draws_hash();
    layer_draws(c);
    EXPECT_EQ(c.draws_hash(), a);
    frame_draws(c);
    EXPECT_NE(c.draws_hash(), a);
    c.clear({1, 1, 1, 1});
    c.line({1, 1}, {5, 5}, LineStyle{});
    const auto b = c.draws_hash();
    c.clear({1, 1, 1, 1});
    c.line({1, 1}, {5, 6}, LineStyle{});
    EXPECT_NE(c.draws_hash(), b);
}

TEST(CanvasLayer, AResizeDropsTheLayer) {
    Canvas c(params(20, 20, 1));
    layer_draws(c);
    c.draw();
    c.save_layer();
    c.resize(21, 20);
    c.clear({1, 1, 1, 1});
    c.draw();
    EXPECT_FALSE(c.has_layer());
}

}  // namespace
}  // namespace phasespace::render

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

/// Whether every pixel of `image` outside `r` has alpha 0 (nothing drawn on a clear background).
bool blank_outside(const io::Image& image, const PixelRect& r) {
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) {
            const bool inside = x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1;
            if (!inside && image.get(x, y).a != 0) return false;
        }
    return true;
}

TEST(CanvasLayer, DrawsBoundsHoldEveryPixelTheDrawsTouch) {
    // wide lines with sharp miter joins and square caps, dashes, an outlined marker, a polygon
    // and text, each alone on a clear canvas at scale 1 and 2: no pixel outside the bounds
    for (const float scale : {1.0f, 2.0f}) {
        for (const int samples : {1, 4}) {
            RenderParams p = params(90, 70, samples);
            p.scale = scale;
            Canvas c(p);
            const auto check = [&](const char* what) {
                const PixelRect r = c.draws_bounds();
                EXPECT_FALSE(r.empty()) << what;
                const io::Image image = c.render();
                EXPECT_TRUE(blank_outside(image, r)) << what << " scale " << scale;
                EXPECT_TRUE(r.x0 >= 0 && r.y0 >= 0 && r.x1 <= image.width() &&
                            r.y1 <= image.height())
                    << what;
            };
            c.clear({0, 0, 0, 0});
            const std::vector<glm::vec2> sharp = {{20, 20}, {60, 25}, {21, 30}, {70, 50}};
            c.polyline(sharp, LineStyle{.width = 9, .color = {0.2f, 0.5f, 0.9f, 1}});
            check("miter polyline");
            c.clear({0, 0, 0, 0});
            c.polyline(sharp, LineStyle{.width = 7,
                                        .color = {0.9f, 0.5f, 0.1f, 0.6f},
                                        .dash = 6,
                                        .gap = 3,
                                        .cap = LineCap::square});
            check("dashed square caps");
            c.clear({0, 0, 0, 0});
            c.marker({45, 35}, MarkerStyle{.shape = MarkerShape::diamond,
                                           .size = 14,
                                           .fill = {1, 0, 0, 1},
                                           .outline = {0, 0, 0, 1},
                                           .outline_width = 3});
            check("marker");
            c.clear({0, 0, 0, 0});
            const std::vector<glm::vec2> tri = {{30, 10}, {60, 40}, {35, 60}};
            c.polygon(tri, {0.1f, 0.8f, 0.3f, 0.7f});
            check("polygon");
            c.clear({0, 0, 0, 0});
            c.text("t = 1.25 s", {40, 30}, text::TextStyle{}, {0, 0, 0, 1});
            check("text");
        }
    }
}

TEST(CanvasLayer, PartialRestoresAndReadsGiveTheWholeFrame) {
    // frames drawn over the layer with only the rectangles the last and this frame's draws
    // reach restored and read back: each frame equals a whole render of the layer and its draws
    for (const int samples : {1, 4}) {
        Canvas c(params(200, 120, samples)), whole(params(200, 120, samples));
        layer_draws(c);
        c.draw();
        c.save_layer();
        io::Image frame;
        c.clear({0, 0, 0, 0});
        c.draw_over_layer();
        c.read_into(frame);
        std::vector<PixelRect> drawn;
        for (int k = 0; k < 6; ++k) {
            const glm::vec2 at{8.0f + 9.0f * static_cast<float>(k), 12.0f + 3.0f * (k % 3)};
            // a marker and a short line here, another marker far off: apart, two rectangles
            const auto draws = [&](Canvas& canvas) {
                canvas.marker(at, MarkerStyle{.size = 7, .fill = {0, 0, 0, 1}});
                const std::vector<glm::vec2> tail = {at, at + glm::vec2{6, 9}};
                canvas.polyline(tail, LineStyle{.width = 3, .color = {0.9f, 0.1f, 0.1f, 0.5f}});
                canvas.marker({190.0f - 2.0f * static_cast<float>(k), 110}, MarkerStyle{.size = 3});
            };
            c.clear({0, 0, 0, 0});
            draws(c);
            const std::vector<PixelRect> now = c.draws_rects();
            EXPECT_EQ(now.size(), 2u) << "the far marker apart";
            std::vector<PixelRect> both = drawn;
            both.insert(both.end(), now.begin(), now.end());
            c.draw_over_layer(both);
            c.read_rects_into(frame, both);
            drawn = now;
            layer_draws(whole);
            draws(whole);
            EXPECT_TRUE(frame == whole.render()) << samples << " samples, frame " << k;
        }
    }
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

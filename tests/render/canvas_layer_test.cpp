// Canvas layers: a frame drawn over a saved layer has the pixels of one frame drawing the layer's
// draws and its own, and the layer is what was saved, not what was drawn since.
#include <gtest/gtest.h>

#include <algorithm>
#include <glm/vec2.hpp>
#include <span>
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

TEST(MergeRects, NeighboursMergeFarOnesStayAndAtMostIsHonoured) {
    const PixelRect a{0, 0, 10, 10}, b{12, 0, 22, 10}, far{200, 200, 210, 210}, none{5, 5, 5, 9};
    // a and b: their union grows by 2 x 10 px; far would grow it by far more than 32 x 32
    EXPECT_EQ(merge_rects({a, none, far, b}), (std::vector<PixelRect>{a.united(b), far}));
    // at most one: everything in one rectangle
    EXPECT_EQ(merge_rects({a, far, b}, 1), (std::vector<PixelRect>{PixelRect{0, 0, 210, 210}}));
    EXPECT_TRUE(merge_rects({none}).empty());
    // an overlap (negative growth) merges first
    EXPECT_EQ(merge_rects({PixelRect{0, 0, 50, 50}, far, PixelRect{40, 40, 90, 90}}, 2),
              (std::vector<PixelRect>{PixelRect{0, 0, 90, 90}, far}));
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

TEST(CanvasLayer, DrawsWithinTheRectanglesOfChangedPrintsGiveTheWholeFrame) {
    // a frame whose draws over the layer are the last frame's but for a moving marker and a
    // growing polygon, drawn anew only within the reach of the draws whose print changed (a
    // frame box, a translucent line and a label drawn the same again keep their pixels): each
    // frame equals a whole render; the prints of equal draws are equal wherever in the arrays
    for (const int samples : {1, 4}) {
        Canvas c(params(200, 120, samples)), whole(params(200, 120, samples));
        layer_draws(c);
        c.draw();
        c.save_layer();
        const auto draws = [](Canvas& canvas, int k) {
            if (k % 2 == 1) canvas.marker({150, 20}, MarkerStyle{.size = 5});  // shifts the rest
            canvas.rect({2, 2}, {198, 118}, {0, 0, 0, 0}, {0.1f, 0.1f, 0.1f, 1}, 2);
            const std::vector<glm::vec2> line = {{10, 100}, {190, 60}};
            canvas.polyline(line, LineStyle{.width = 6, .color = {0.2f, 0.5f, 0.9f, 0.5f}});
            const float x = 20.0f + 17.0f * static_cast<float>(k);
            canvas.marker({x, 70}, MarkerStyle{.size = 9, .fill = {0.9f, 0.1f, 0.1f, 1}});
            const std::vector<glm::vec2> poly = {{120, 80}, {130.0f + 4.0f * k, 85}, {125, 110}};
            canvas.polygon(poly, {0.1f, 0.8f, 0.3f, 0.6f});
        };
        c.clear({0, 0, 0, 0});
        draws(c, 0);
        c.draw_over_layer();
        io::Image frame;
        c.read_into(frame);
        std::vector<DrawPrint> last = c.draw_prints();
        for (int k = 1; k < 6; ++k) {
            c.clear({0, 0, 0, 0});
            draws(c, k);
            const std::vector<DrawPrint> now = c.draw_prints();
            std::vector<PixelRect> changed;
            const auto add_missing = [&changed](const std::vector<DrawPrint>& from,
                                                const std::vector<DrawPrint>& in) {
                for (const DrawPrint& p : from)
                    if (std::find(in.begin(), in.end(), p) == in.end()) changed.push_back(p.reach);
            };
            add_missing(last, now);
            add_missing(now, last);
            // the frame box, the line and the polygon's old self: in both, or the marker of
            // odd frames (in one): 2 or 3 changed draws per side, never the frame box
            EXPECT_GE(changed.size(), 4u);
            EXPECT_LE(changed.size(), 6u);
            for (const PixelRect& r : changed) EXPECT_LT(r.x1 - r.x0, 190) << "frame " << k;
            ASSERT_TRUE(c.draw_within(changed));
            c.read_rects_into(frame, changed);
            last = now;
            layer_draws(whole);
            draws(whole, k);
            EXPECT_TRUE(frame == whole.render()) << samples << " samples, frame " << k;
        }
    }
}

TEST(CanvasLayer, DrawWithinRefusesTheCpuLinePath) {
    // the CPU line path rewrites the pixels of its batch past any scissor: draw_within draws
    // nothing and says so, and the frame drawn whole instead is right
    RenderParams p = params(80, 60, 1);
    p.cpu_lines_min_segments = 2;
    Canvas c(p);
    layer_draws(c);
    c.draw();
    c.save_layer();
    c.clear({0, 0, 0, 0});
    const std::vector<glm::vec2> solid = {{5, 5}, {40, 50}, {75, 10}};
    c.polyline(solid, LineStyle{.width = 2, .color = {0, 0, 0, 1}});
    const std::uint64_t before = c.draws_done();
    const PixelRect all{0, 0, 80, 60};
    EXPECT_FALSE(c.draw_within(std::span(&all, 1)));
    EXPECT_EQ(c.draws_done(), before);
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

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/common.hpp>

#include "render/canvas.h"
#include "text/font.h"

namespace phasespace::render {
namespace {

using io::Image;
using io::Rgba8;

const text::Font& font() {
    static const text::Font f = text::Font::load_default();
    return f;
}

Canvas canvas(int w, int h, float scale = 1) {
    RenderParams p;
    p.width = w;
    p.height = h;
    p.scale = scale;
    return Canvas(p);
}

/// Bounding box of the pixels with alpha >= 128 (min inclusive, max exclusive, in px).
text::TextBox ink_box(const Image& im) {
    text::TextBox box{{1e9f, 1e9f}, {-1e9f, -1e9f}};
    for (int y = 0; y < im.height(); ++y) {
        for (int x = 0; x < im.width(); ++x) {
            if (im.get(x, y).a < 128) continue;
            box.min = glm::min(box.min, glm::vec2(x, y));
            box.max = glm::max(box.max, glm::vec2(x + 1, y + 1));
        }
    }
    return box;
}

/// GL_LINEAR sample of the R8 atlas at uv (texel centres at (i + 0.5) / size, clamped).
float sample_atlas(glm::vec2 uv) {
    const text::Font& f = font();
    const float x = uv.x * f.atlas_width() - 0.5f, y = uv.y * f.atlas_height() - 0.5f;
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const float fx = x - x0, fy = y - y0;
    auto at = [&](int i, int j) {
        i = std::clamp(i, 0, f.atlas_width() - 1);
        j = std::clamp(j, 0, f.atlas_height() - 1);
        return f.atlas()[static_cast<std::size_t>(j) * f.atlas_width() + i] / 255.0f;
    };
    return (at(x0, y0) * (1 - fx) + at(x0 + 1, y0) * fx) * (1 - fy) +
           (at(x0, y0 + 1) * (1 - fx) + at(x0 + 1, y0 + 1) * fx) * fy;
}

TEST(CanvasText, DrawsTheInkTheFontMeasures) {
    Canvas c = canvas(220, 70);
    c.clear({0, 0, 0, 0});
    const text::TextStyle style{.size_px = 32};
    c.text("Hxy\\omega", {10.3f, 45.6f}, style, {1, 0, 0, 1});
    const Image im = c.render();
    const text::TextBox drawn = ink_box(im);
    const text::TextBox measured = font().measure("Hxy\\omega", {10.3f, 45.6f}, style);
    EXPECT_NEAR(drawn.min.x, measured.min.x, 1.0);
    EXPECT_NEAR(drawn.min.y, measured.min.y, 1.0);
    EXPECT_NEAR(drawn.max.x, measured.max.x, 1.0);
    EXPECT_NEAR(drawn.max.y, measured.max.y, 1.0);
    int solid = 0;
    for (int y = 0; y < im.height(); ++y) {
        for (int x = 0; x < im.width(); ++x) {
            const Rgba8 p = im.get(x, y);
            if (p.a == 255) {
                ++solid;
                EXPECT_EQ(p, (Rgba8{255, 0, 0, 255}));
            }
        }
    }
    EXPECT_GT(solid, 200);
}

TEST(CanvasText, CoverageIsTheSdfFormulaOfTheAtlas) {
    // Horizontal text: every quad is an axis-aligned rectangle, uv linear across it.
    Canvas c = canvas(160, 50);
    c.clear({0, 0, 0, 0});
    const text::TextStyle style{.size_px = 24};
    const glm::vec2 anchor{8.4f, 34.2f};
    c.text("Rg\\alpha", anchor, style, {0, 0, 1, 1});
    const Image im = c.render();
    std::vector<float> expected(160 * 50, 0.0f);
    for (const text::GlyphQuad& q : font().layout("Rg\\alpha", anchor, style)) {
        const float k = font().sdf_px_per_unit(q.size_px > 0 ? q.size_px : style.size_px);
        for (int y = 0; y < 50; ++y) {
            for (int x = 0; x < 160; ++x) {
                const glm::vec2 p{x + 0.5f, y + 0.5f};
                const glm::vec2 t = (p - q.pos[0]) / (q.pos[2] - q.pos[0]);
                if (t.x < 0 || t.x >= 1 || t.y < 0 || t.y >= 1) continue;
                const glm::vec2 uv{q.uv[0].x + (q.uv[1].x - q.uv[0].x) * t.x,
                                   q.uv[0].y + (q.uv[3].y - q.uv[0].y) * t.y};
                const float d = sample_atlas(uv);
                const float a = std::clamp(0.5f + (d - font().sdf_edge()) * k, 0.0f, 1.0f);
                float& e = expected[static_cast<std::size_t>(y) * 160 + x];
                e = a + e * (1 - a);
            }
        }
    }
    int worst = 0;
    double sum = 0;
    for (int y = 0; y < 50; ++y) {
        for (int x = 0; x < 160; ++x) {
            const float e = expected[static_cast<std::size_t>(y) * 160 + x];
            worst =
                std::max(worst, std::abs(im.get(x, y).a - static_cast<int>(std::lround(e * 255))));
            sum += e;
        }
    }
    EXPECT_GT(sum, 100);  // there is ink
    EXPECT_LE(worst, 6);  // filtering precision of the GL sampler
}

TEST(CanvasText, VerticalTextIsRotatedAndScaleScalesIt) {
    const text::TextStyle style{.size_px = 20, .vertical = true};
    Canvas c = canvas(40, 120, 2);
    c.clear({0, 0, 0, 0});
    c.text("phase", {25, 110}, style, {0, 0, 0, 1});
    const text::TextBox drawn = ink_box(c.render());
    text::TextStyle doubled = style;
    doubled.size_px = 40;
    const text::TextBox measured = font().measure("phase", {50, 220}, doubled);
    EXPECT_GT(drawn.max.y - drawn.min.y, 2 * (drawn.max.x - drawn.min.x));
    EXPECT_NEAR(drawn.min.x, measured.min.x, 1.5);
    EXPECT_NEAR(drawn.min.y, measured.min.y, 1.5);
    EXPECT_NEAR(drawn.max.x, measured.max.x, 1.5);
    EXPECT_NEAR(drawn.max.y, measured.max.y, 1.5);
}

TEST(CanvasText, TextIsDrawnInOrderWithOtherPrimitives) {
    Canvas c = canvas(100, 40);
    c.clear({1, 1, 1, 1});
    c.text("M", {10, 32}, {.size_px = 32}, {0, 0, 0, 1});
    c.rect({0, 0}, {100, 40}, {1, 0, 0, 0.5f});  // over the text
    const Image im = c.render();
    const text::TextBox m = font().measure("M", {10, 32}, {.size_px = 32});
    const Rgba8 p = im.get(static_cast<int>(m.min.x) + 1, static_cast<int>(m.max.y) - 2);
    EXPECT_NEAR(p.r, 128, 2);  // black text under 50% red
    EXPECT_EQ(p.g, 0);
    const Rgba8 q = im.get(95, 5);
    EXPECT_EQ(q.r, 255);
    EXPECT_NEAR(q.g, 128, 1);
    EXPECT_NEAR(q.b, 128, 1);
}

}  // namespace
}  // namespace phasespace::render

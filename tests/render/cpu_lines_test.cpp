// The CPU line path (render/cpu_lines.h) against the GL one, against coverage computed here,
// across thread counts, and inside the Canvas (which batches go to it, layers).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "core/error.h"
#include "render/canvas.h"
#include "render/cpu_lines.h"
#include "render/draw_list.h"
#include "spirals.h"

namespace phasespace::render {
namespace {

using io::Image;

const Color white{1, 1, 1, 1};
const Color transparent{0, 0, 0, 0};

RenderParams params(int w, int h, int cpu_lines_min_segments, float scale = 1) {
    RenderParams p;
    p.width = w;
    p.height = h;
    p.scale = scale;
    p.cpu_lines_min_segments = cpu_lines_min_segments;
    return p;
}

/// Coverage of the pixel centred on p by the capsule a-b of half width `half` (the box filter
/// of polyline.frag), computed independently of both paths.
double capsule_coverage(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b, double half) {
    const glm::dvec2 d = b - a;
    const double len2 = glm::dot(d, d);
    const double s = len2 > 0 ? std::clamp(glm::dot(p - a, d) / len2, 0.0, 1.0) : 0.0;
    const double dist = glm::length(p - (a + s * d));
    return std::clamp(std::min(dist + 0.5, half) - std::max(dist - 0.5, -half), 0.0, 1.0);
}

/// Curves of every kind the CPU path takes: smooth spirals in several widths, colour ramps,
/// a zigzag of sharp turns (round joins), dots, tiny segments, lines leaving every edge.
void draw_curves(Canvas& c, Color background) {
    c.clear(background);
    test::draw_spirals(c, {60, 45}, 7, 0.03f);
    std::vector<glm::vec2> zigzag;
    for (int i = 0; i < 12; ++i) zigzag.push_back({8.0f + 9 * i, i % 2 == 0 ? 70.0f : 84.0f});
    c.polyline(zigzag, {.width = 3, .color = {0.9f, 0.5f, 0.1f, 1}});
    c.line({30, 20}, {30, 20}, {.width = 6, .color = {0.2f, 0.8f, 0.2f, 1}});  // a dot
    c.polyline(std::vector<glm::vec2>{{5, 5}, {5.6f, 5.3f}, {6.1f, 5.9f}, {6.5f, 6.6f}},
               {.width = 2, .color = {0, 0, 0, 1}});
    c.line({-20, 10}, {140, 30}, {.width = 2.5f, .color = {0.5f, 0, 0.5f, 1}});
    c.line({110, -15}, {118.7f, 120}, {.width = 4, .color = {0, 0.5f, 0.5f, 1}});
    c.line({-5, 89.6f}, {125, 89.6f}, {.width = 1.5f, .color = {0.3f, 0.3f, 0.9f, 1}});
}

TEST(CpuLines, MatchesTheGlPathWithinRounding) {
    // The same geometry and coverage as the GL shaders: the paths differ only in how they
    // round (llvmpipe converts the shader's colour to 8 bits and blends in fixed point, the
    // CPU blends in float), a level per blend at most, so by at most three levels where
    // three lines overlap, and by more than one at under 1% of the pixels.
    for (const float scale : {1.0f, 2.0f}) {
        for (const Color background : {white, transparent}) {
            Canvas gl_canvas(params(121, 91, -1, scale));
            Canvas cpu_canvas(params(121, 91, 0, scale));
            draw_curves(gl_canvas, background);
            draw_curves(cpu_canvas, background);
            const Image gl = gl_canvas.render();
            const Image cpu = cpu_canvas.render();
            EXPECT_EQ(gl_canvas.cpu_segment_count(), 0u);
            EXPECT_EQ(cpu_canvas.cpu_segment_count(), cpu_canvas.segment_count());
            EXPECT_GT(cpu_canvas.segment_count(), 500u);
            int worst = 0, over_one = 0, inked = 0;
            std::vector<int> where;
            for (int y = 0; y < gl.height(); ++y) {
                for (int x = 0; x < gl.width(); ++x) {
                    const io::Rgba8 p = gl.get(x, y), q = cpu.get(x, y);
                    // Straight alpha: compare premultiplied values, which is what was blended.
                    auto pre = [](io::Rgba8 v, std::uint8_t c) { return c * v.a / 255; };
                    const int d = std::max(
                        {std::abs(p.a - q.a), std::abs(pre(p, p.r) - pre(q, q.r)),
                         std::abs(pre(p, p.g) - pre(q, q.g)), std::abs(pre(p, p.b) - pre(q, q.b))});
                    if (d > worst) {
                        worst = d;
                        where = {x, y, p.r, p.g, p.b, p.a, q.r, q.g, q.b, q.a};
                    }
                    over_one += d > 1;
                    inked +=
                        p.a != static_cast<int>(255 * background.a) || p.r != 255 * background.r;
                }
            }
            EXPECT_LE(worst, 3) << "scale " << scale << ", background alpha " << background.a
                                << " at " << testing::PrintToString(where);
            EXPECT_LT(over_one, gl.width() * gl.height() / 100);
            EXPECT_GT(inked, gl.width() * gl.height() / 8) << "the curves cover the image";
        }
    }
}

TEST(CpuLines, AHorizontalLineHasTheBoxFilterCoverage) {
    // Width 2 centred on y = 20.25: rows centred 0.75, 0.25 and 1.25 px away are covered
    // 0.75, 1 and 0.25 (rounded to 191, 255, 64); the rows beyond it not at all.
    Canvas c(params(40, 40, 0));
    c.clear(transparent);
    c.line({4, 20.25f}, {36, 20.25f}, {.width = 2, .color = {1, 0, 0, 1}});
    const Image im = c.render();
    ASSERT_EQ(c.cpu_segment_count(), 1u);
    for (int x = 8; x < 32; ++x) {
        EXPECT_EQ(im.get(x, 18).a, 0) << x;
        EXPECT_EQ(im.get(x, 19).a, 191) << x;
        EXPECT_EQ(im.get(x, 20).a, 255) << x;
        EXPECT_EQ(im.get(x, 21).a, 64) << x;
        EXPECT_EQ(im.get(x, 22).a, 0) << x;
        EXPECT_EQ(im.get(x, 20).r, 255);
        EXPECT_EQ(im.get(x, 20).g, 0);
    }
    // The round caps: the disc of radius 1 (+ the filter) around each end, nothing past it.
    EXPECT_EQ(im.get(1, 20).a, 0);
    EXPECT_GT(im.get(3, 20).a, 100);
    EXPECT_EQ(im.get(38, 20).a, 0);
}

TEST(CpuLines, AGentleJointBlendsEachPixelOnce) {
    // Two segments meeting at 25 degrees: near the joint's inner side both capsules cover
    // pixels, and blending both there would give 1 - (1 - a)(1 - b), more than either. Cut on
    // the bisector, every pixel has the coverage of one of the two segments, never more.
    const glm::dvec2 a{8.3, 30.4}, b{34.6, 30.1};
    const double turn = 25 * std::numbers::pi / 180;
    const glm::dvec2 e = b + 26.0 * glm::dvec2(std::cos(turn), -std::sin(turn));
    constexpr double half = 3;
    Canvas c(params(64, 48, 0));
    c.clear(transparent);
    c.polyline(std::vector<glm::vec2>{glm::vec2(a), glm::vec2(b), glm::vec2(e)},
               {.width = static_cast<float>(2 * half), .color = {0, 0, 1, 1}});
    const Image im = c.render();
    ASSERT_EQ(c.cpu_segment_count(), 2u);
    int both = 0;
    for (int y = 0; y < 48; ++y) {
        for (int x = 0; x < 64; ++x) {
            const glm::dvec2 p{x + 0.5, y + 0.5};
            const double ca = capsule_coverage(p, a, b, half), cb = capsule_coverage(p, b, e, half);
            const double once = 255 * std::max(ca, cb);
            EXPECT_LE(im.get(x, y).a, once + 1.0) << x << "," << y;
            const double twice = 255 * (1 - (1 - ca) * (1 - cb));
            if (twice - once > 12) {
                ++both;
                EXPECT_LT(im.get(x, y).a, twice - 6) << x << "," << y;
            }
        }
    }
    EXPECT_GT(both, 2) << "pixels where double blending would show";
}

/// A strip with adjacency (the end points repeated) for CpuLines::draw, as the Canvas lays
/// polylines out.
void add_strip(std::vector<LineVertex>& v, std::vector<LineRange>& ranges,
               const std::vector<glm::vec2>& points, std::uint32_t color, float half) {
    const std::size_t first = v.size();
    v.push_back({points.front(), color, 0, {half, 0, 0, 0}});
    for (const glm::vec2& p : points) v.push_back({p, color, 0, {half, 0, 0, 0}});
    v.push_back(v.back());
    ranges.push_back({first, v.size() - first});
}

TEST(CpuLines, SameBytesForAnyThreadCount) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> unit(0, 1);
    std::vector<LineVertex> v;
    std::vector<LineRange> ranges;
    for (int k = 0; k < 300; ++k) {
        std::vector<glm::vec2> points;
        const glm::vec2 centre{40 + 220 * unit(rng), 30 + 140 * unit(rng)};
        const float rx = 10 + 80 * unit(rng), ry = 10 + 60 * unit(rng), phase = 6 * unit(rng);
        for (int i = 0; i < 200; ++i) {
            const float t = phase + 0.05f * static_cast<float>(i);
            points.push_back(centre + glm::vec2(rx * std::cos(t), ry * std::sin(t)));
        }
        const auto byte = [&] { return static_cast<std::uint32_t>(255 * unit(rng)); };
        add_strip(v, ranges, points, byte() | byte() << 8 | byte() << 16 | 255u << 24,
                  0.4f + 2 * unit(rng));
    }
    const int w = 300, h = 200;
    std::vector<std::uint8_t> background(static_cast<std::size_t>(w) * h * 4);
    for (std::size_t i = 0; i < background.size(); i += 4) {  // premultiplied, any alpha
        background[i + 3] = static_cast<std::uint8_t>(255 * unit(rng));
        for (int c = 0; c < 3; ++c)
            background[i + c] = static_cast<std::uint8_t>(background[i + 3] * unit(rng));
    }
    CpuLines lines;
    std::vector<std::uint8_t> one = background;
    lines.draw(v, ranges, one, w, h, 1);
    EXPECT_NE(one, background);
    for (const int threads : {2, 3, 5, 16}) {
        std::vector<std::uint8_t> many = background;
        lines.draw(v, ranges, many, w, h, threads);
        EXPECT_EQ(many, one) << threads << " threads";
    }
}

TEST(CpuLines, FarAwayPointsAndTooFewPixelsAreHarmless) {
    // A segment with ends 1e15 px away crosses the frame as the line through it; one whose
    // length overflows a float (ends 1e30 px away) is not drawn, as the GL path draws nothing
    // for it either; a buffer too small for the size asked is an error, not an overrun.
    std::vector<LineVertex> v;
    std::vector<LineRange> ranges;
    add_strip(v, ranges, {{-1e15f, 20.25f}, {1e15f, 20.25f}}, 0xff0000ffu, 1);
    add_strip(v, ranges, {{-1e30f, 5}, {1e30f, 5}}, 0xff00ff00u, 1);
    add_strip(v, ranges, {{1e30f, -1e30f}, {1e30f, 1e30f}}, 0xff00ff00u, 1);  // off the frame
    std::vector<std::uint8_t> pixels(40 * 30 * 4, 0);
    CpuLines lines;
    lines.draw(v, ranges, pixels, 40, 30);
    const auto alpha = [&](int x, int y) { return pixels[((29 - y) * 40 + x) * 4 + 3]; };
    EXPECT_EQ(alpha(0, 19), 191);
    EXPECT_EQ(alpha(39, 20), 255);
    EXPECT_EQ(alpha(20, 21), 64);
    EXPECT_EQ(alpha(20, 25), 0);
    int green = 0;
    for (std::size_t i = 1; i < pixels.size(); i += 4) green += pixels[i];
    EXPECT_EQ(green, 0);
    std::vector<std::uint8_t> small(40 * 29 * 4);
    EXPECT_THROW(lines.draw(v, ranges, small, 40, 30), Error);
}

TEST(CpuLines, TheCanvasSendsOnlyLargeOpaqueSolidBatchesWithoutMsaa) {
    auto orbits = [](Canvas& c, const LineStyle& style, int count) {
        c.clear(white);
        for (int k = 0; k < count; ++k) {
            std::vector<glm::vec2> orbit;
            for (int i = 0; i < 101; ++i) {
                const float t = 0.11f * static_cast<float>(i) + static_cast<float>(k);
                orbit.push_back(
                    {100 + (20 + k % 50) * std::cos(t), 80 + (15 + k % 40) * std::sin(t)});
            }
            c.polyline(orbit, style);
        }
        c.render();
    };
    const LineStyle solid{.width = 2, .color = {0, 0, 0, 1}};
    RenderParams p = params(200, 160, 2000);
    Canvas c(p);
    orbits(c, solid, 30);  // 3 000 segments in one batch
    EXPECT_EQ(c.cpu_segment_count(), c.segment_count());
    EXPECT_GE(c.segment_count(), 2000u);
    orbits(c, solid, 5);  // 500
    EXPECT_EQ(c.cpu_segment_count(), 0u);
    orbits(c, {.width = 2, .color = {0, 0, 0, 0.5f}}, 30);  // translucent
    EXPECT_EQ(c.cpu_segment_count(), 0u);
    orbits(c, {.width = 2, .color = {0, 0, 0, 1}, .dash = 4, .gap = 2}, 30);  // dashed
    EXPECT_EQ(c.cpu_segment_count(), 0u);
    orbits(c, {.width = 2, .color = {0, 0, 0, 1}, .cap = LineCap::butt}, 30);  // butt caps
    EXPECT_EQ(c.cpu_segment_count(), 0u);
    p.samples = 4;
    Canvas msaa(p);
    orbits(msaa, solid, 30);
    EXPECT_EQ(msaa.cpu_segment_count(), 0u);
    EXPECT_GE(msaa.segment_count(), 2000u);
}

TEST(CpuLines, ABatchReadsBackOnlyItsReachAndGivesTheWholeFramesBytes) {
    // Small batches between GL draws (tick marks between texts): each goes to the CPU path over
    // the rectangle its lines reach. The reference is the path as it was, written here: the
    // whole frame without the lines, read back, and CpuLines::draw over all of it.
    RenderParams p = params(200, 150, 0);
    Canvas c(p);
    const LineStyle tick{.width = 1.5f, .color = {0.1f, 0.2f, 0.7f, 1}};
    auto draw = [&](bool lines) {
        c.clear(white);
        c.rect({10, 10}, {60, 60}, {0.9f, 0.1f, 0.1f, 1});  // GL, before and away from them
        c.marker({100, 75}, {.size = 12, .fill = {0.1f, 0.6f, 0.2f, 1}});
        if (!lines) return;
        c.line({120, 100}, {180, 112}, tick);
        c.line({150, 20}, {150, 80}, tick);
        c.line({195, 140}, {260, 160}, tick);  // over the frame's corner
        c.polyline(std::vector<glm::vec2>{{20, 130}, {40, 120}, {NAN, 0}, {60, 140}, {90, 128}},
                   {.width = 3, .color = {0, 0, 0, 1}});
    };
    draw(false);
    const Image under = c.render();
    draw(true);
    const Image got = c.render();
    EXPECT_GT(c.cpu_segment_count(), 0u);
    // the lines on the CPU over the whole frame below them (opaque: premultiplied = straight)
    const int w = under.width(), h = under.height();
    std::vector<std::uint8_t> bottom_up(static_cast<std::size_t>(w) * h * 4);
    for (int y = 0; y < h; ++y)
        std::copy_n(under.bytes().data() + static_cast<std::size_t>(y) * w * 4, w * 4,
                    bottom_up.data() + static_cast<std::size_t>(h - 1 - y) * w * 4);
    std::vector<LineRange> ranges;
    for (const DrawCommand& cmd : c.draw_list().commands())
        if (cmd.kind == DrawKind::lines)
            ranges.push_back(
                {static_cast<std::size_t>(cmd.first), static_cast<std::size_t>(cmd.count)});
    ASSERT_EQ(ranges.size(), 5u);  // the polyline is two runs: the NaN splits it
    CpuLines().draw(c.draw_list().line_vertices(), ranges, bottom_up, w, h);
    int inked = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::uint8_t* q =
                bottom_up.data() + (static_cast<std::size_t>(h - 1 - y) * w + x) * 4;
            const io::Rgba8 want{q[0], q[1], q[2], q[3]};
            ASSERT_EQ(got.get(x, y), want) << x << " " << y;
            inked += !(want == under.get(x, y));
        }
    EXPECT_GT(inked, 200);  // the lines are there
}

TEST(CpuLines, ALayerAndTheFrameOverItGiveTheBytesOfOneDraw) {
    // Grid lines and text by GL, then CPU lines, then GL markers: the layer keeps them all,
    // and CPU lines drawn over the restored layer blend onto it as onto a fresh frame.
    auto base = [](Canvas& c) {
        c.clear(white);
        c.line({0, 40.5f}, {160, 40.5f}, {.width = 1, .color = {0.8f, 0.8f, 0.8f, 1}});
        std::vector<glm::vec2> spiral;
        for (int i = 0; i < 400; ++i) {
            const float t = 0.05f * static_cast<float>(i), r = 5 + 1.5f * t;
            spiral.push_back({80 + r * std::cos(t), 60 + r * std::sin(t)});
        }
        c.polyline(spiral, {.width = 2, .color = {0.8f, 0.3f, 0, 1}});
        c.marker({80, 60}, {.size = 8, .fill = {0, 0, 1, 1}});
    };
    auto over = [](Canvas& c) {
        std::vector<glm::vec2> wave;
        for (int i = 0; i < 300; ++i) {
            const float x = 0.5f * static_cast<float>(i);
            wave.push_back({x + 5, 60 + 30 * std::sin(0.08f * x)});
        }
        c.polyline(wave, {.width = 3, .color = {0, 0.5f, 0.2f, 1}});
        c.text("t = 1.25 s", {10, 20}, {.size_px = 12}, {0, 0, 0, 1});
    };
    Canvas layered(params(160, 120, 0));
    base(layered);
    layered.draw();
    EXPECT_GT(layered.cpu_segment_count(), 100u);
    layered.save_layer();
    layered.clear(white);
    over(layered);
    layered.draw_over_layer();
    EXPECT_GT(layered.cpu_segment_count(), 20u);
    Image from_layer;
    layered.read_into(from_layer);

    Canvas once(params(160, 120, 0));
    base(once);
    over(once);
    const Image whole = once.render();
    EXPECT_TRUE(from_layer == whole);
}

}  // namespace
}  // namespace phasespace::render

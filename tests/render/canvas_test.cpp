#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <vector>

#include <glm/geometric.hpp>

#include "core/error.h"
#include "render/canvas.h"
#include "spirals.h"

namespace phasespace::render {
namespace {

using io::Image;
using io::Rgba8;

const Color red{1, 0, 0, 1};
const Color blue{0, 0, 1, 1};
const Color white{1, 1, 1, 1};
const Color transparent{0, 0, 0, 0};

RenderParams params(int w, int h, int samples = 1, Backend backend = Backend::auto_) {
    RenderParams p;
    p.width = w;
    p.height = h;
    p.samples = samples;
    p.backend = backend;
    return p;
}

/// Sum of alpha / 255 over the pixels of column x.
double column_coverage(const Image& im, int x) {
    double sum = 0;
    for (int y = 0; y < im.height(); ++y) sum += im.get(x, y).a / 255.0;
    return sum;
}

/// Sum of alpha / 255 over the whole image: the covered area in px^2.
double covered_area(const Image& im) {
    double sum = 0;
    for (int y = 0; y < im.height(); ++y) {
        for (int x = 0; x < im.width(); ++x) sum += im.get(x, y).a / 255.0;
    }
    return sum;
}

double shoelace(const std::vector<glm::vec2>& p) {
    double twice = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const glm::vec2 a = p[i], b = p[(i + 1) % p.size()];
        twice += double(a.x) * b.y - double(b.x) * a.y;
    }
    return std::abs(twice) / 2;
}

/// A scene with every primitive, translucent and opaque.
void draw_scene(Canvas& c) {
    c.clear({0.1f, 0.2f, 0.3f, 0.5f});
    std::vector<glm::vec2> spiral;
    std::vector<Color> ramp;
    for (int i = 0; i < 400; ++i) {
        const float t = i * 0.05f, r = 5 + t * 2;
        spiral.push_back({60 + r * std::cos(t), 45 + r * std::sin(t)});
        ramp.push_back({1 - i / 400.0f, 0.5f, i / 400.0f, 0.3f + 0.7f * i / 400.0f});
    }
    c.polyline(spiral, ramp, {.width = 2});
    c.polyline(spiral, {.width = 1.5f, .color = {0, 1, 0, 1}, .dash = 5, .gap = 3});
    c.polygon(std::vector<glm::vec2>{{10, 10}, {50, 20}, {30, 30}, {45, 70}, {5, 60}},
              {1, 0.5f, 0, 0.6f}, LineStyle{.width = 1, .color = {0, 0, 0, 1}});
    c.rect({70, 5}, {110, 25}, {0, 0, 1, 0.5f}, {1, 1, 1, 1}, 1.5f);
    for (int k = 0; k < 5; ++k) {
        c.marker({20.0f + 18 * k, 80}, {.shape = static_cast<MarkerShape>(k),
                                        .size = 10,
                                        .fill = {1, 0, 1, 0.8f},
                                        .outline = {0, 0, 0, 1},
                                        .outline_width = 1});
    }
    c.line({0, 89.5f}, {120, 89.5f}, {.width = 1, .color = white});
    c.text("E(q, \\dot{q}) = \\omega^2", {60, 60}, {.size_px = 14, .halign = text::HAlign::center},
           {0, 0, 0, 0.9f});
    c.text("q_1", {115, 80}, {.size_px = 11, .vertical = true}, white);
}

TEST(Canvas, OddSizeKeepsOrientationAndChannels) {
    Canvas c(params(67, 45));
    c.clear(transparent);
    c.marker({10, 10}, {.shape = MarkerShape::disc, .size = 12, .fill = red});
    c.rect({50, 30}, {67, 45}, blue);
    const Image im = c.render();
    ASSERT_EQ(im.width(), 67);
    ASSERT_EQ(im.height(), 45);
    EXPECT_EQ(im.get(10, 10), (Rgba8{255, 0, 0, 255}));  // red disc top-left, not flipped
    EXPECT_EQ(im.get(58, 37), (Rgba8{0, 0, 255, 255}));  // blue square bottom-right
    EXPECT_EQ(im.get(58, 7), (Rgba8{0, 0, 0, 0}));       // top-right is empty
    EXPECT_EQ(im.get(10, 37), (Rgba8{0, 0, 0, 0}));      // bottom-left is empty
    EXPECT_EQ(im.get(66, 44), (Rgba8{0, 0, 255, 255}));  // the last pixel is reached
    EXPECT_EQ(im.get(66, 29), (Rgba8{0, 0, 0, 0}));
}

TEST(Canvas, TranslucentFillOverTransparentHasStraightAlpha) {
    Canvas c(params(31, 17));
    c.clear(transparent);
    c.rect({0, 0}, {31, 17}, {1, 0, 0, 0.5f});
    const Image im = c.render();
    const Rgba8 p = im.get(15, 8);
    EXPECT_EQ(p.r, 255);
    EXPECT_EQ(p.g, 0);
    EXPECT_EQ(p.b, 0);
    EXPECT_NEAR(p.a, 128, 1);
}

TEST(Canvas, TranslucentFillOverOpaqueBlendsOver) {
    Canvas c(params(9, 7));
    c.clear(white);
    c.rect({0, 0}, {9, 7}, {1, 0, 0, 0.5f});
    const Rgba8 p = c.render().get(4, 3);
    EXPECT_EQ(p.r, 255);
    EXPECT_NEAR(p.g, 128, 1);
    EXPECT_NEAR(p.b, 128, 1);
    EXPECT_EQ(p.a, 255);
}

/// A w x h image whose pixel x, y is a colour made from x and y (every pixel another), alpha `a`.
void fill_pattern(Image& im, std::uint8_t a) {
    for (int y = 0; y < im.height(); ++y)
        for (int x = 0; x < im.width(); ++x)
            im.set(x, y,
                   {static_cast<std::uint8_t>(x * 7), static_cast<std::uint8_t>(y * 5),
                    static_cast<std::uint8_t>((x + y) * 3), a});
}

TEST(Canvas, AnImageAtWholePixelsLandsPixelForPixelAtEveryScale) {
    for (const float scale : {1.0f, 2.0f}) {
        RenderParams p = params(40, 30);
        p.scale = scale;
        Canvas c(p);
        c.clear(white);
        // 23 x 17 output pixels from output pixel (5, 4): logical corners at scale 2 are halves
        const int w = 23, h = 17, x0 = 5, y0 = 4;
        Image& im = c.image({x0 / scale, y0 / scale}, {(x0 + w) / scale, (y0 + h) / scale}, w, h);
        fill_pattern(im, 255);
        im.set(3, 2, {0, 0, 0, 0});  // a transparent pixel shows what is below
        const Image out = c.render();
        for (int y = 0; y < out.height(); ++y)
            for (int x = 0; x < out.width(); ++x) {
                const bool inside =
                    x >= x0 && x < x0 + w && y >= y0 && y < y0 + h && !(x == x0 + 3 && y == y0 + 2);
                Rgba8 want{255, 255, 255, 255};
                if (inside) {
                    want = {static_cast<std::uint8_t>((x - x0) * 7),
                            static_cast<std::uint8_t>((y - y0) * 5),
                            static_cast<std::uint8_t>((x - x0 + y - y0) * 3), 255};
                }
                ASSERT_EQ(out.get(x, y), want) << x << " " << y << " at scale " << scale;
            }
    }
}

TEST(Canvas, AStretchedImageTakesThePixelUnderEachCentre) {
    Canvas c(params(40, 20));
    c.clear(white);
    Image& im = c.image({0, 0}, {40, 20}, 4, 2);  // each image pixel 10 x 10 output pixels
    fill_pattern(im, 255);
    const Image out = c.render();
    for (int y = 0; y < 20; ++y)
        for (int x = 0; x < 40; ++x) {
            const int u = x / 10, v = y / 10;
            ASSERT_EQ(out.get(x, y),
                      (Rgba8{static_cast<std::uint8_t>(u * 7), static_cast<std::uint8_t>(v * 5),
                             static_cast<std::uint8_t>((u + v) * 3), 255}))
                << x << " " << y;
        }
}

TEST(Canvas, ATranslucentImageBlendsOverAndItsMemoryIsReused) {
    Canvas c(params(16, 8));
    c.clear(white);
    Image* first = &c.image({0, 0}, {16, 8}, 16, 8);
    fill_pattern(*first, 128);
    Image out = c.render();
    // straight alpha a over white: v a / 255 + 255 (1 - a / 255), one level of rounding
    for (int x = 0; x < 16; ++x) {
        const double a = 128 / 255.0;
        const Rgba8 got = out.get(x, 5);
        EXPECT_NEAR(got.r, x * 7 * a + 255 * (1 - a), 1.0) << x;
        EXPECT_NEAR(got.g, 25 * a + 255 * (1 - a), 1.0) << x;
        EXPECT_EQ(got.a, 255);
    }
    // the next frame: the same size gets the same memory, and only the new bytes show
    c.clear(white);
    Image& again = c.image({0, 0}, {16, 8}, 16, 8);
    EXPECT_EQ(&again, first);
    EXPECT_EQ(again.bytes().data(), first->bytes().data());
    fill_pattern(again, 255);
    again.set(0, 0, {1, 2, 3, 255});
    out = c.render();
    EXPECT_EQ(out.get(0, 0), (Rgba8{1, 2, 3, 255}));
    EXPECT_EQ(out.get(15, 7), (Rgba8{105, 35, 66, 255}));
}

TEST(Canvas, AnImagesBoundsAndHashFollowItsRectangleAndPixels) {
    Canvas c(params(64, 48));
    c.clear(white);
    fill_pattern(c.image({10, 8}, {30, 20}, 20, 12), 255);
    // its rectangle plus the 2 px every bound has
    EXPECT_EQ(c.draws_bounds(), (PixelRect{8, 6, 32, 22}));
    const auto a = c.draws_hash();
    c.clear(white);
    Image& im = c.image({10, 8}, {30, 20}, 20, 12);
    fill_pattern(im, 255);
    EXPECT_EQ(c.draws_hash(), a);
    im.set(19, 11, {0, 0, 0, 255});  // one pixel: another hash (what caches a layer keys on)
    EXPECT_NE(c.draws_hash(), a);
    EXPECT_THROW(c.image({0, 0}, {1, 1}, 0, 1), InvalidInput);
}

TEST(Canvas, TwoPixelLineMeasuresTwoPixelsAcross) {
    Canvas c(params(80, 60));
    c.clear(transparent);
    c.line({5, 20.3f}, {75, 20.3f}, {.width = 2, .color = red});
    // 30 degrees: a column crosses the line over width / cos(30 deg).
    c.line({5, 35}, {75, 35 + 70 * std::tan(std::numbers::pi_v<float> / 6)},
           {.width = 2, .color = blue});
    const Image im = c.render();
    double horizontal = 0;
    for (int y = 10; y < 30; ++y) horizontal += im.get(40, y).a / 255.0;
    EXPECT_NEAR(horizontal, 2.0, 0.1);
    double slanted = 0;
    for (int y = 31; y < 60; ++y) slanted += im.get(40, y).a / 255.0;
    EXPECT_NEAR(slanted * std::cos(std::numbers::pi / 6), 2.0, 0.1);
    EXPECT_EQ(im.get(40, 20).r, 255);
    EXPECT_EQ(im.get(40, 20).b, 0);
}

TEST(Canvas, CapsEndTheLineWhereAsked) {
    // A 2 px line 20.4 px long: butt adds nothing, square 1 px each end, round a half disc.
    struct Case {
        LineCap cap;
        double area;
    };
    for (const Case& k : {Case{LineCap::butt, 2 * 20.4}, Case{LineCap::square, 2 * 22.4},
                          Case{LineCap::round, 2 * 20.4 + std::numbers::pi}}) {
        Canvas c(params(40, 20));
        c.clear(transparent);
        c.line({9.8f, 10.3f}, {30.2f, 10.3f}, {.width = 2, .color = red, .cap = k.cap});
        const Image im = c.render();
        // (The radial box filter of a round cap overestimates its half discs by ~0.25 px^2.)
        EXPECT_NEAR(covered_area(im), k.area, k.cap == LineCap::round ? 0.3 : 0.05)
            << static_cast<int>(k.cap);
        if (k.cap == LineCap::butt) {
            EXPECT_NEAR(column_coverage(im, 9), 0.2 * 2, 0.02);  // the line starts at x = 9.8
            EXPECT_EQ(column_coverage(im, 8), 0);
            EXPECT_NEAR(column_coverage(im, 30), 0.2 * 2, 0.02);  // and ends at x = 30.2
        }
    }
}

TEST(Canvas, DashedLineHasTheDashPeriodAsked) {
    Canvas c(params(120, 10));
    c.clear(transparent);
    c.line({2, 5}, {118, 5}, {.width = 2, .color = red, .dash = 6, .gap = 4});
    const Image im = c.render();
    std::vector<int> rises;
    int on_pixels = 0;
    for (int x = 1; x < im.width(); ++x) {
        const bool was = im.get(x - 1, 5).a >= 128, is = im.get(x, 5).a >= 128;
        if (is && !was) rises.push_back(x);
        if (x > 10 && x < 110 && is) ++on_pixels;
    }
    ASSERT_GE(rises.size(), 10u);
    for (std::size_t i = 1; i < rises.size(); ++i) EXPECT_EQ(rises[i] - rises[i - 1], 10);
    EXPECT_NEAR(on_pixels / 99.0, 0.6, 0.05);  // dash / (dash + gap)
}

TEST(Canvas, NonConvexPolygonCoversItsShoelaceArea) {
    const std::vector<glm::vec2> l_shape{{10.3f, 8.7f},  {60.2f, 8.7f},  {60.2f, 25.1f},
                                         {28.6f, 25.1f}, {28.6f, 70.4f}, {10.3f, 70.4f}};
    std::vector<glm::vec2> star;
    for (int k = 0; k < 10; ++k) {
        const double t = std::numbers::pi * k / 5, r = k % 2 == 0 ? 30 : 12;
        star.push_back({float(100 + r * std::sin(t)), float(45 - r * std::cos(t))});
    }
    const std::vector<glm::vec2>* shapes[] = {&l_shape, &star};
    for (const std::vector<glm::vec2>* shape : shapes) {
        Canvas c(params(140, 90));
        c.clear(transparent);
        c.polygon(*shape, {0.2f, 0.8f, 0.3f, 1});
        const Image im = c.render();
        EXPECT_NEAR(covered_area(im) / shoelace(*shape), 1.0, 0.01);
    }
}

TEST(Canvas, TranslucentPolylineHasNoBeadAtJoints) {
    for (const int samples : {1, 4}) {
        SCOPED_TRACE(samples);
        Canvas c(params(60, 60, samples));
        c.clear(transparent);
        // A right angle and a sharp zig, 6 px wide, alpha 0.5.
        const std::vector<glm::vec2> pts{{10, 10}, {40, 10}, {40, 40}, {12, 48}};
        c.polyline(pts, {.width = 6, .color = {1, 0, 0, 0.5f}});
        const Image im = c.render();
        const int mid = im.get(25, 10).a;
        EXPECT_NEAR(mid, 128, 1);
        EXPECT_NEAR(im.get(40, 10).a, mid, 1);  // the joints
        EXPECT_NEAR(im.get(40, 40).a, mid, 1);
        EXPECT_NEAR(im.get(39, 39).a, mid, 1);
        EXPECT_NEAR(im.get(41, 11).a, mid, 1);
        EXPECT_EQ(im.get(40, 10).r, 255);
    }
}

TEST(Canvas, DistinctTranslucentPolylinesBlendOverEachOther) {
    // More translucent polylines than the 8-bit stencil has values: the per-polyline
    // exclusivity must not leak from one polyline to the next, before or after it wraps.
    Canvas c(params(64, 64));
    c.clear(transparent);
    const Color half_red{1, 0, 0, 0.5f};
    for (int i = 0; i < 300; ++i) {
        const float y = 2.5f + static_cast<float>(i % 20) * 3;
        c.line({40, y}, {60, y}, {.width = 1, .color = half_red});  // 15 on top of each other
    }
    c.line({5, 20.5f}, {30, 20.5f}, {.width = 3, .color = half_red});
    c.line({17.5f, 5}, {17.5f, 35}, {.width = 3, .color = half_red});
    const Image im = c.render();
    EXPECT_NEAR(im.get(10, 20).a, 128, 1);
    EXPECT_NEAR(im.get(17, 30).a, 128, 1);
    EXPECT_NEAR(im.get(17, 20).a, 191, 1);  // 1 - (1 - 0.5)^2
    EXPECT_NEAR(im.get(50, 2).a, 255 * (1 - std::pow(0.5, 15)), 1);
}

TEST(Canvas, SmoothCurvesHaveNoSeamsOrOverlapsAtJoints) {
    // 400 joints, each shared by two bisector-cut quads: inside the band every pixel is
    // covered exactly once, for opaque (one pass) and translucent (two-pass) lines alike.
    std::vector<glm::vec2> circle;
    for (int i = 0; i <= 400; ++i) {
        const double t = 2 * std::numbers::pi * i / 400;
        circle.push_back({float(60.3 + 50 * std::cos(t)), float(60.6 + 50 * std::sin(t))});
    }
    for (const float alpha : {1.0f, 0.5f}) {
        RenderParams p = params(121, 121);
        p.simplify_tolerance = 0;
        Canvas c(p);
        c.clear(transparent);
        c.polyline(circle, {.width = 8, .color = {0, 0, 1, alpha}});
        const Image im = c.render();
        const int expected = static_cast<int>(std::lround(alpha * 255));
        int inside = 0;
        for (int y = 0; y < 121; ++y) {
            for (int x = 0; x < 121; ++x) {
                const double r = std::hypot(x + 0.5 - 60.3, y + 0.5 - 60.6);
                if (std::abs(r - 50) < 3.4) {
                    ++inside;
                    ASSERT_NEAR(im.get(x, y).a, expected, 1) << x << "," << y << " alpha " << alpha;
                }
            }
        }
        EXPECT_GT(inside, 2000);
        // The ring's area, 2 pi r w, to 0.5%.
        EXPECT_NEAR(covered_area(im) / alpha, 2 * std::numbers::pi * 50 * 8, 0.005 * 2513);
    }
}

TEST(Canvas, PerVertexColourRampShowsAtBothEnds) {
    Canvas c(params(100, 20));
    c.clear(transparent);
    const std::vector<glm::vec2> pts{{5, 10}, {50, 10}, {95, 10}};
    const std::vector<Color> colors{red, {0.5f, 0, 0.5f, 1}, blue};
    c.polyline(pts, colors, {.width = 4});
    const Image im = c.render();
    const Rgba8 start = im.get(6, 10), middle = im.get(50, 10), end = im.get(94, 10);
    EXPECT_GE(start.r, 245);
    EXPECT_LE(start.b, 10);
    EXPECT_LE(end.r, 10);
    EXPECT_GE(end.b, 245);
    EXPECT_NEAR(middle.r, 128, 2);
    EXPECT_NEAR(middle.b, 128, 2);
}

TEST(Canvas, FadingTrailAlphaFollowsTheVertices) {
    Canvas c(params(100, 20));
    c.clear(transparent);
    std::vector<glm::vec2> pts;
    std::vector<Color> colors;
    for (int i = 0; i <= 90; ++i) {
        pts.push_back({5.0f + i, 10});
        colors.push_back({1, 0, 0, i / 90.0f});
    }
    c.polyline(pts, colors, {.width = 4});
    const Image im = c.render();
    EXPECT_NEAR(im.get(50, 10).a, 255 * 45 / 90.0, 3);
    EXPECT_NEAR(im.get(20, 10).a, 255 * 15 / 90.0, 3);
    EXPECT_EQ(im.get(50, 10).r, 255);
}

TEST(Canvas, MarkersCoverTheirShapesArea) {
    struct Case {
        MarkerShape shape;
        double area;  // of a 20 px marker
    };
    for (const Case& k : {Case{MarkerShape::disc, std::numbers::pi * 100},
                          Case{MarkerShape::square, 400}, Case{MarkerShape::diamond, 200}}) {
        Canvas c(params(41, 37));
        c.clear(transparent);
        c.marker({20.3f, 18.6f}, {.shape = k.shape, .size = 20, .fill = blue});
        EXPECT_NEAR(covered_area(c.render()) / k.area, 1.0, 0.01);
    }
}

TEST(Canvas, MarkerOutlineIsDrawnOverTheFill) {
    Canvas c(params(41, 41));
    c.clear(transparent);
    c.marker({20.5f, 20.5f}, {.size = 30, .fill = blue, .outline = red, .outline_width = 3});
    const Image im = c.render();
    EXPECT_EQ(im.get(20, 20), (Rgba8{0, 0, 255, 255}));
    EXPECT_EQ(im.get(20, 5), (Rgba8{255, 0, 0, 255}));  // on the edge (radius 15)
    EXPECT_EQ(im.get(20, 2), (Rgba8{0, 0, 0, 0}));
}

TEST(Canvas, CloseVerticesAreMergedBeforeUpload) {
    RenderParams p = params(50, 50);
    p.simplify_tolerance = 0;
    Canvas c(p);
    c.clear(transparent);
    std::vector<glm::vec2> pts;
    for (int i = 0; i <= 1000; ++i) pts.push_back({5 + 0.04f * i, 25});  // 0.04 px apart
    c.polyline(pts, {.width = 2, .color = red});
    const Image im = c.render();
    // 40 px: no segment shorter than 0.5 px, none much longer than the 0.04 px spacing more.
    EXPECT_LE(c.segment_count(), 80u);
    EXPECT_GE(c.segment_count(), 75u);
    EXPECT_NEAR(column_coverage(im, 25), 2.0, 0.1);
    EXPECT_EQ(im.get(44, 25).a, 255);  // the end point is kept
}

TEST(Canvas, SmoothCurvesAreSimplifiedWithinTolerance) {
    std::vector<glm::vec2> circle;
    std::vector<Color> ramp;
    for (int i = 0; i <= 1000; ++i) {
        const double t = 2 * std::numbers::pi * i / 1000;
        circle.push_back({float(120 + 100 * std::cos(t)), float(120 + 100 * std::sin(t))});
        ramp.push_back({i / 1000.0f, 0, 1 - i / 1000.0f, 1});
    }
    RenderParams exact = params(240, 240);
    exact.simplify_tolerance = 0;
    Canvas a(exact), b(params(240, 240));
    for (Canvas* c : {&a, &b}) {
        c->clear(transparent);
        c->polyline(circle, ramp, {.width = 2});
    }
    const Image ia = a.render(), ib = b.render();
    EXPECT_EQ(a.segment_count(), 1000u);  // 0.63 px apart: nothing merged
    EXPECT_LT(b.segment_count(), 200u);
    // Premultiplied values (what the eye sees over any background) agree within the
    // tolerance's worth of edge coverage (1/9 px: 28.3 levels).
    int worst = 0;
    for (int y = 0; y < 240; ++y) {
        for (int x = 0; x < 240; ++x) {
            const Rgba8 p = ia.get(x, y), q = ib.get(x, y);
            for (auto [u, v] : {std::pair{p.r, q.r}, {p.g, q.g}, {p.b, q.b}}) {
                worst = std::max(worst, std::abs(u * p.a - v * q.a) / 255);
            }
            worst = std::max(worst, std::abs(p.a - q.a));
        }
    }
    EXPECT_LE(worst, 29);
    // The chords lie up to the tolerance inside the circle: the ring shrinks by at most
    // 1/9 px of radius in 100 (0.11%), plus what the joints take.
    EXPECT_NEAR(covered_area(ia), covered_area(ib), 0.002 * covered_area(ia));
    EXPECT_NEAR(covered_area(ia), 2 * 2 * std::numbers::pi * 100, 0.002 * covered_area(ia));
}

TEST(Canvas, ScaleMultipliesTheOutput) {
    RenderParams p = params(30, 20);
    p.scale = 2;
    Canvas c(p);
    EXPECT_EQ(c.width(), 60);
    EXPECT_EQ(c.height(), 40);
    c.clear(transparent);
    c.line({2, 10}, {28, 10}, {.width = 2, .color = red});
    const Image im = c.render();
    EXPECT_NEAR(column_coverage(im, 30), 4.0, 0.1);
    EXPECT_EQ(im.get(30, 20).a, 255);
}

TEST(Canvas, SolidLinesMatchTheFullLineShaderPixelForPixel) {
    // Solid round-cap lines go through a lean shader variant; a dashed line whose dash is far
    // longer than the line goes through the full shader, where the dash factor is exactly 1
    // except for the antialiased start of the first dash (within half a pixel of the line's
    // first point). Every other pixel must be the same byte for byte: opaque curves, a colour
    // ramp, several widths, at 1x and 2x, without and with MSAA.
    for (const auto& [scale, samples] :
         {std::pair{1.0f, 1}, std::pair{2.0f, 1}, std::pair{1.0f, 4}}) {
        RenderParams p = params(97, 83, samples);
        p.scale = scale;
        Canvas c(p);
        std::vector<std::pair<glm::vec2, float>> starts;  // first point, width (logical px)
        auto draw = [&](float dash, float gap) {
            c.clear(white);
            starts = test::draw_spirals(c, {48, 41}, 5, 0.02f, {.dash = dash, .gap = gap});
            c.line({3, 3}, {90, 70}, {.width = 2.5f, .color = red, .dash = dash, .gap = gap});
            starts.push_back({{3, 3}, 2.5f});
            return c.render();
        };
        const Image solid = draw(0, 0);
        const Image full = draw(1e7f, 1);
        ASSERT_EQ(solid.width(), full.width());
        int compared = 0, differing = 0, inked = 0;
        for (int y = 0; y < solid.height(); ++y) {
            for (int x = 0; x < solid.width(); ++x) {
                const glm::vec2 centre = (glm::vec2(x, y) + 0.5f) / scale;  // logical px
                const bool near_start = std::ranges::any_of(starts, [&](const auto& st) {
                    return glm::distance(centre, st.first) < 0.5f * st.second + 1.5f;
                });
                if (near_start) continue;
                ++compared;
                if (!(solid.get(x, y) == full.get(x, y))) ++differing;
                if (!(solid.get(x, y) == Rgba8{255, 255, 255, 255})) ++inked;
            }
        }
        EXPECT_EQ(differing, 0) << "of " << compared << " pixels, scale " << scale << ", samples "
                                << samples;
        EXPECT_GT(inked, compared / 10) << "the lines cover a good part of the image";
        EXPECT_FALSE(solid == draw(4, 4)) << "a real dash pattern differs";
    }
}

TEST(Canvas, RendersTheSameBytesTwiceAndAfterReuse) {
    Canvas c(params(121, 91));
    draw_scene(c);
    const Image first = c.render();
    const Image second = c.render();
    EXPECT_TRUE(first == second);
    c.clear(red);
    c.rect({0, 0}, {10, 10}, blue);
    const Image other = c.render();
    EXPECT_FALSE(other == first);
    draw_scene(c);
    Image again;
    c.render_into(again);
    EXPECT_TRUE(again == first);
}

TEST(Canvas, ResizeKeepsTheContextAndRendersTheNewSize) {
    Canvas c(params(40, 30));
    GlContext* context = &c.context();
    c.clear(transparent);
    c.marker({35, 25}, {.size = 8, .fill = red});
    EXPECT_EQ(c.render().get(35, 25), (Rgba8{255, 0, 0, 255}));
    c.resize(23, 61);
    c.clear(blue);
    c.marker({20, 55}, {.size = 4, .fill = red});
    const Image im = c.render();
    EXPECT_EQ(&c.context(), context);
    ASSERT_EQ(im.width(), 23);
    ASSERT_EQ(im.height(), 61);
    EXPECT_EQ(im.get(20, 55), (Rgba8{255, 0, 0, 255}));
    EXPECT_EQ(im.get(2, 2), (Rgba8{0, 0, 255, 255}));
}

TEST(Canvas, OsmesaAndEglRenderIdenticalBytes) {
    if (!backend_available(Backend::osmesa) || !backend_available(Backend::egl)) {
        GTEST_SKIP() << "needs both backends";
    }
    Canvas a(params(121, 91, 1, Backend::osmesa));
    Canvas b(params(121, 91, 1, Backend::egl));
    EXPECT_EQ(a.context().backend(), Backend::osmesa);
    EXPECT_EQ(b.context().backend(), Backend::egl);
    draw_scene(a);
    draw_scene(b);
    const Image ia = a.render();
    const Image ib = b.render();
    EXPECT_TRUE(ia == ib);
    EXPECT_GT(covered_area(ia), 0);
}

/// The scene's bytes as rendered by a child process with LP_NUM_THREADS=`threads`.
std::string render_in_child(int threads) {
    const auto file =
        std::filesystem::temp_directory_path() /
        ("phasespace-lp-" + std::to_string(::getpid()) + "-" + std::to_string(threads));
    const std::string command =
        "LP_NUM_THREADS=" + std::to_string(threads) + " PHASESPACE_TEST_DUMP=" + file.string() +
        " " + std::filesystem::read_symlink("/proc/self/exe").string() +
        " --gtest_filter=Canvas.SameBytesForAnyLlvmpipeThreadCount >/dev/null";
    EXPECT_EQ(std::system(command.c_str()), 0) << command;
    std::ifstream in(file, std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    std::filesystem::remove(file);
    return bytes.str();
}

TEST(Canvas, SameBytesForAnyLlvmpipeThreadCount) {
    Canvas c(params(121, 91));
    draw_scene(c);
    const Image im = c.render();
    const std::string here(reinterpret_cast<const char*>(im.bytes().data()), im.bytes().size());
    if (const char* dump = std::getenv("PHASESPACE_TEST_DUMP")) {
        std::ofstream(dump, std::ios::binary) << here;
        return;
    }
    EXPECT_TRUE(render_in_child(1) == here);
    EXPECT_TRUE(render_in_child(3) == here);
}

TEST(Canvas, FourSamplesWorkAndAgreeWithOne) {
    Canvas one(params(121, 91, 1));
    Canvas four(params(121, 91, 4));
    EXPECT_EQ(four.samples(), 4);
    draw_scene(one);
    draw_scene(four);
    const Image a = one.render(), b = four.render();
    EXPECT_FALSE(a == b);
    double diff = 0;
    for (std::size_t i = 0; i < a.bytes().size(); ++i)
        diff += std::abs(a.bytes()[i] - b.bytes()[i]);
    EXPECT_LT(diff / a.bytes().size(), 3.0);  // mean difference under 3 levels
    four.clear(transparent);
    four.marker({10, 10}, {.size = 12, .fill = red});
    EXPECT_EQ(four.render().get(10, 10), (Rgba8{255, 0, 0, 255}));
}

TEST(Canvas, RendersAtTheMaximumWidthAndHeight) {
    for (const auto& [w, h] : {std::pair{16384, 6}, std::pair{6, 16384}}) {
        Canvas c(params(w, h));
        c.clear(transparent);
        c.rect({float(w - 3), float(h - 3)}, {float(w), float(h)}, red);
        c.rect({0, 0}, {3, 3}, blue);
        const Image im = c.render();
        EXPECT_EQ(im.get(w - 1, h - 1), (Rgba8{255, 0, 0, 255}));
        EXPECT_EQ(im.get(1, 1), (Rgba8{0, 0, 255, 255}));
        EXPECT_EQ(im.get(w / 2, h / 2), (Rgba8{0, 0, 0, 0}));
    }
}

TEST(Canvas, NonFiniteAndFarAwayPointsAreHarmless) {
    Canvas c(params(40, 30));
    c.clear(transparent);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    // NaN splits the polyline into two pieces; the far-away polygon is clipped.
    c.polyline(std::vector<glm::vec2>{{2, 5}, {18, 5}, {nan, 3}, {22, 5}, {38, 5}},
               {.width = 2, .color = red});
    c.polygon(std::vector<glm::vec2>{{-1e30f, -1e30f}, {1e30f, 20}, {10, 1e30f}}, blue);
    c.polygon(std::vector<glm::vec2>{{0, 0}, {inf, 0}, {5, 5}}, blue);
    c.marker({inf, 3}, {});
    const Image im = c.render();
    EXPECT_EQ(im.get(10, 5).r, 255);
    EXPECT_EQ(im.get(30, 5).r, 255);
    EXPECT_LT(im.get(20, 5).a, 10);  // the gap where the NaN was
}

TEST(Canvas, RejectsBadSamplesAndSizes) {
    EXPECT_THROW(Canvas(params(10, 10, 3)), InvalidInput);
    Canvas c(params(10, 10));
    c.resize(20000, 10);
    c.clear(transparent);
    EXPECT_THROW(c.render(), Error);
}

class ShaderOverride : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = std::filesystem::temp_directory_path() /
               ("phasespace-shaders-" + std::to_string(::getpid()));
        std::filesystem::remove_all(dir_);
        std::filesystem::copy(std::filesystem::path(PHASESPACE_SOURCE_DIR) / "shaders", dir_);
    }
    void TearDown() override { std::filesystem::remove_all(dir_); }
    std::filesystem::path dir_;
};

TEST_F(ShaderOverride, ACopyOfTheShadersRendersTheSame) {
    RenderParams p = params(121, 91);
    Canvas embedded(p);
    p.shader_dir = dir_;
    Canvas from_disk(p);
    draw_scene(embedded);
    draw_scene(from_disk);
    EXPECT_TRUE(embedded.render() == from_disk.render());
}

TEST_F(ShaderOverride, ABrokenShaderReportsItsFileAndTheGlslLog) {
    std::ofstream(dir_ / "polyline.frag") << "#version 450 core\nvoid main() { oops; }\n";
    RenderParams p = params(10, 10);
    p.shader_dir = dir_;
    try {
        Canvas c(p);
        FAIL() << "no error";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find((dir_ / "polyline.frag").string()), std::string::npos) << what;
        EXPECT_NE(what.find("oops"), std::string::npos) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
}

TEST_F(ShaderOverride, ALinkErrorNamesTheFiles) {
    // Compiles alone, but the fragment shader's input matches no geometry shader output.
    std::ofstream(dir_ / "marker.frag")
        << "#version 450 core\nin vec3 no_such_input;\nout vec4 o;\n"
           "void main() { o = vec4(no_such_input, 1.0); }\n";
    RenderParams p = params(10, 10);
    p.shader_dir = dir_;
    try {
        Canvas c(p);
        FAIL() << "no error";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find((dir_ / "marker.vert").string()), std::string::npos) << what;
        EXPECT_NE(what.find("marker.frag"), std::string::npos) << what;
        EXPECT_NE(what.find("link error"), std::string::npos) << what;
    }
}

TEST_F(ShaderOverride, AMissingShaderFileIsNamed) {
    std::filesystem::remove(dir_ / "marker.geom");
    RenderParams p = params(10, 10);
    p.shader_dir = dir_;
    try {
        Canvas c(p);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find((dir_ / "marker.geom").string()), std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace phasespace::render

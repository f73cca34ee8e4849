// The vector back end (render/vector.h): every primitive of the draw list on a PDF page looks
// as it does on the GL canvas (the page rasterised by poppler's pdftocairo, compared by SSIM
// and by the amount of ink), regions become images by their segment count, pages, SVG's one
// page, deterministic bytes, and a recording canvas that does not draw.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "compare/metrics.h"
#include "compare/ssim.h"
#include "core/error.h"
#include "io/png.h"
#include "render/canvas.h"
#include "render/vector.h"

namespace phasespace {
namespace {

using render::Canvas;
using render::Color;

constexpr int kW = 161, kH = 121;  // odd sizes

std::filesystem::path temp_dir() {
    static const std::filesystem::path dir = [] {
        auto d = std::filesystem::temp_directory_path() /
                 ("phasespace-vector-test-" + std::to_string(getpid()));
        std::filesystem::create_directories(d);
        return d;
    }();
    return dir;
}

/// Removes temp_dir() at the end of the run unless $PHASESPACE_KEEP_TEST_FILES is set.
class TempCleanup : public ::testing::Environment {
  public:
    void TearDown() override {
        if (!std::getenv("PHASESPACE_KEEP_TEST_FILES")) {
            std::error_code ec;
            std::filesystem::remove_all(temp_dir(), ec);
        }
    }
};
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new TempCleanup);

render::RenderParams params(bool record) {
    render::RenderParams p;
    p.width = kW;
    p.height = kH;
    p.record_only = record;
    return p;
}

std::string pdf_of(Canvas& c, const render::VectorParams& vp = {}) {
    render::VectorDocument doc(vp);
    doc.add_page(
        {c.draw_list(), c.font(), c.width(), c.height(), c.width() * 0.75, c.height() * 0.75});
    return doc.finish();
}

/// The PDF rasterised by pdftocairo at 96 dpi (one pixel per output px).
io::Image rasterise(const std::string& pdf, const std::string& name) {
    const std::filesystem::path in = temp_dir() / (name + ".pdf");
    const std::filesystem::path out = temp_dir() / name;
    std::ofstream(in, std::ios::binary) << pdf;
    const std::string cmd =
        "pdftocairo -png -singlefile -r 96 '" + in.string() + "' '" + out.string() + "'";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    return io::read_png(out.string() + ".png");
}

/// Sum over pixels of how far the luma (over white) is from the background's: the ink.
double ink(const io::Image& im, double background_luma) {
    double sum = 0;
    for (int y = 0; y < im.height(); ++y) {
        for (int x = 0; x < im.width(); ++x) {
            const io::Rgba8 p = im.get(x, y);
            const double a = p.a / 255.0;
            auto over_white = [&](double v) { return v * a + 255 * (1 - a); };
            const double luma =
                0.299 * over_white(p.r) + 0.587 * over_white(p.g) + 0.114 * over_white(p.b);
            sum += std::abs(luma - background_luma);
        }
    }
    return sum;
}

/// Draws `draw` on the GL canvas and on a recording one; the PDF's raster matches the PNG.
void expect_same(const std::string& name, const std::function<void(Canvas&)>& draw,
                 double min_ssim = 0.97, double ink_tolerance = 0.12) {
    Canvas gl(params(false));
    Canvas rec(params(true));
    for (Canvas* c : {&gl, &rec}) {
        c->clear({1, 1, 1, 1});
        draw(*c);
    }
    const io::Image png = gl.render();
    io::write_png(temp_dir() / (name + "-gl.png"), png);
    const io::Image pdf = rasterise(pdf_of(rec), name);
    ASSERT_EQ(pdf.width(), png.width());
    ASSERT_EQ(pdf.height(), png.height());
    const double s = compare::gaussian_ssim(png, pdf);
    EXPECT_GE(s, min_ssim) << name;
    const double a = ink(png, 255), b = ink(pdf, 255);
    EXPECT_GT(a, 0) << name;
    EXPECT_NEAR(b / a, 1.0, ink_tolerance) << name << ": ink " << a << " (GL) vs " << b << " (PDF)";
    std::cout << name << ": ssim " << s << ", ink ratio " << b / a << "\n";
}

const Color kRed{0.85f, 0.1f, 0.05f, 1}, kBlue{0.1f, 0.2f, 0.9f, 1};

TEST(VectorPage, PolylinesWithWidthsCapsAndDashes) {
    expect_same("lines", [](Canvas& c) {
        const glm::vec2 zig[] = {{10, 20}, {40, 60}, {70, 15}, {100, 70}, {150, 30}};
        c.polyline(zig, render::LineStyle{.width = 3, .color = kRed});
        // thin lines on pixel centres: PDF viewers snap hairlines to pixels (poppler's stroke
        // adjustment), the GL canvas draws them where they are
        c.line({10, 90.5f}, {150, 90.5f}, render::LineStyle{.width = 1, .color = kBlue});
        c.line({20, 105}, {60, 105},
               render::LineStyle{.width = 8, .color = kBlue, .cap = render::LineCap::butt});
        c.line({90, 105}, {130, 105},
               render::LineStyle{.width = 8, .color = kRed, .cap = render::LineCap::square});
        c.line({10, 80}, {150, 80},
               render::LineStyle{.width = 2, .color = kRed, .dash = 8, .gap = 5});
    });
}

TEST(VectorPage, ColourRampsAndTranslucentLines) {
    expect_same("ramps", [](Canvas& c) {
        std::vector<glm::vec2> pts;
        std::vector<Color> cols;
        for (int k = 0; k <= 60; ++k) {
            const float t = static_cast<float>(k) / 60.0f;
            pts.push_back({80 + 60 * std::cos(6.2f * t), 60 + 45 * std::sin(6.2f * t)});
            cols.push_back({t, 0.2f, 1 - t, 1});
        }
        c.polyline(pts, cols, render::LineStyle{.width = 4});
        const glm::vec2 cross[] = {{10, 10}, {150, 110}};
        c.polyline(cross, render::LineStyle{.width = 10, .color = {0, 0.5f, 0, 0.4f}});
    });
}

TEST(VectorPage, MarkersOfEveryShapeRectanglesAndPolygons) {
    expect_same("markers", [](Canvas& c) {
        const render::MarkerShape shapes[] = {
            render::MarkerShape::disc, render::MarkerShape::square, render::MarkerShape::diamond,
            render::MarkerShape::plus, render::MarkerShape::cross};
        float x = 18;
        for (const render::MarkerShape s : shapes) {
            c.marker({x, 25}, render::MarkerStyle{.shape = s, .size = 18, .fill = kRed});
            c.marker({x, 60}, render::MarkerStyle{.shape = s,
                                                  .size = 18,
                                                  .fill = {1, 1, 1, 0},
                                                  .outline = kBlue,
                                                  .outline_width = 2});
            x += 30;
        }
        c.rect({10, 80}, {60, 110}, {0.9f, 0.8f, 0.1f, 1}, {0, 0, 0, 1}, 1.5f);
        const glm::vec2 star[] = {{100, 80}, {110, 115}, {80, 92}, {120, 92}, {90, 115}};
        c.polygon(star, {0.2f, 0.6f, 0.2f, 0.6f});
        const glm::vec2 tri[] = {{130, 112}, {155, 112}, {142, 84}};
        c.polygon(tri, kBlue, render::LineStyle{.width = 2, .color = kRed});
    });
}

TEST(VectorPage, TextAtTheLayoutsPlacesAsRealGlyphs) {
    // Text is where outline and SDF renderers differ most; the bar is the same 0.97.
    expect_same(
        "text",
        [](Canvas& c) {
            c.text("E_{kin} = \\omega^2 q", {8, 30},
                   text::TextStyle{.size_px = 20, .valign = text::VAlign::baseline}, {0, 0, 0, 1});
            c.text("\\Delta t \\minus 0.5", {80, 110},
                   text::TextStyle{.size_px = 16, .halign = text::HAlign::center}, kRed);
            c.text("velocity \\dot{q}", {150, 115},
                   text::TextStyle{.size_px = 14, .valign = text::VAlign::top, .vertical = true},
                   kBlue);
        },
        0.97, 0.15);
}

TEST(VectorPage, DenseRegionsBecomeImagesByTheirSegmentCount) {
    Canvas c(params(true));
    const auto draw = [&](render::RegionRaster raster, int segments) {
        c.clear({1, 1, 1, 1});
        c.line({0, 0}, {10, 10}, render::LineStyle{});  // outside the region
        c.begin_region({20, 20}, {140, 100}, raster);
        std::vector<glm::vec2> pts;
        for (int k = 0; k <= segments; ++k) {
            pts.push_back({20 + 120.0f * static_cast<float>(k % 2),
                           20 + 80.0f * static_cast<float>(k) / static_cast<float>(segments)});
        }
        c.polyline(pts, render::LineStyle{.width = 1, .color = kRed});
        c.end_region();
        c.text("axis", {30, 115}, text::TextStyle{}, {0, 0, 0, 1});
        render::VectorParams vp;
        vp.raster_min_segments = 100;
        render::VectorDocument doc(vp);
        const render::VectorPageStats stats =
            doc.add_page({c.draw_list(), c.font(), c.width(), c.height(), 120, 90});
        (void)doc.finish();
        return stats;
    };
    EXPECT_EQ(draw(render::RegionRaster::automatic, 100).regions_rasterised, 0);
    EXPECT_EQ(draw(render::RegionRaster::automatic, 100).vector_segments, 101u);
    const render::VectorPageStats dense = draw(render::RegionRaster::automatic, 400);
    EXPECT_EQ(dense.regions_rasterised, 1);
    EXPECT_EQ(dense.vector_segments, 1u);  // the line outside stays vector
    EXPECT_EQ(draw(render::RegionRaster::never, 400).regions_rasterised, 0);
    EXPECT_EQ(draw(render::RegionRaster::always, 3).regions_rasterised, 1);
}

TEST(VectorPage, AnSvgsBytesDoNotDependOnTheDocumentsTheProcessMadeBefore) {
    // cairo numbers an SVG's surfaces and images from counters of the process; the ids are
    // renumbered per document (a server or a watch makes many)
    Canvas c(params(true));
    c.clear({1, 1, 1, 1});
    c.begin_region({20, 20}, {140, 100}, render::RegionRaster::always);  // an image in the SVG
    const std::vector<glm::vec2> pts = {{20, 20}, {140, 100}};
    c.polyline(pts, render::LineStyle{.width = 1, .color = kRed});
    c.end_region();
    const auto svg = [&] {
        render::VectorParams vp;
        vp.format = render::VectorFormat::svg;
        render::VectorDocument doc(vp);
        (void)doc.add_page({c.draw_list(), c.font(), c.width(), c.height(), 120, 90});
        return doc.finish();
    };
    const std::string first = svg();
    EXPECT_EQ(svg(), first);
    EXPECT_NE(first.find("<g id=\"surface1\">"), std::string::npos);
    EXPECT_NE(first.find("id=\"image1\""), std::string::npos) << first.substr(0, 2000);
    EXPECT_NE(first.find("\"#image1\""), std::string::npos);
}

TEST(VectorPage, ARasterisedRegionLooksAsTheVectorOne) {
    Canvas gl(params(false));
    Canvas rec(params(true));
    for (Canvas* c : {&gl, &rec}) {
        c->clear({1, 1, 1, 1});
        c->rect({20, 20}, {140, 100}, {0.95f, 0.95f, 0.97f, 1});
        c->begin_region({20, 20}, {140, 100}, render::RegionRaster::always);
        std::vector<glm::vec2> pts;
        for (int k = 0; k <= 200; ++k) {
            const float t = static_cast<float>(k) / 200.0f * 12.0f;
            pts.push_back({80 + 50 * std::cos(t) * t / 12, 60 + 35 * std::sin(t) * t / 12});
        }
        c->polyline(pts, render::LineStyle{.width = 2, .color = kBlue});
        c->end_region();
        c->rect({20.5f, 20.5f}, {139.5f, 99.5f}, {0, 0, 0, 0}, {0, 0, 0, 1},
                1);  // on pixel centres
    }
    const io::Image png = gl.render();
    io::write_png(temp_dir() / "region-gl.png", png);
    const io::Image pdf = rasterise(pdf_of(rec), "region");
    EXPECT_GE(compare::gaussian_ssim(png, pdf), 0.97);
    EXPECT_NEAR(ink(pdf, 255) / ink(png, 255), 1.0, 0.1);
}

TEST(VectorPage, AnImageIsEmbeddedUnfilteredAndLandsPixelForPixel) {
    Canvas gl(params(false));
    Canvas rec(params(true));
    for (Canvas* c : {&gl, &rec}) {
        c->clear({1, 1, 1, 1});
        c->rect({30, 20}, {130, 100}, {0.9f, 0.9f, 0.95f, 1});
        io::Image& im = c->image({30, 20}, {130, 100}, 100, 80);
        for (int y = 0; y < 80; ++y)
            for (int x = 0; x < 100; ++x) {
                const bool empty = (x / 10 + y / 10) % 3 == 0;  // transparent squares
                im.set(x, y,
                       {static_cast<std::uint8_t>(x * 2), static_cast<std::uint8_t>(y * 3),
                        static_cast<std::uint8_t>(255 - x - y),
                        static_cast<std::uint8_t>(empty ? 0 : 255)});
            }
    }
    const io::Image png = gl.render();
    const std::string pdf = pdf_of(rec);
    EXPECT_NE(pdf.find("/Interpolate false"), std::string::npos);
    const io::Image page = rasterise(pdf, "image");
    int differ = 0;
    for (int y = 20; y < 100; ++y)
        for (int x = 30; x < 130; ++x) differ += !(page.get(x, y) == png.get(x, y));
    EXPECT_EQ(differ, 0);
    // SVG: one embedded image, no rectangle per pixel
    render::VectorParams vp;
    vp.format = render::VectorFormat::svg;
    const std::string svg = pdf_of(rec, vp);
    EXPECT_NE(svg.find("<image"), std::string::npos);
    EXPECT_LT(svg.size(), 40000u);
}

TEST(VectorDocument, PagesDeterministicBytesAndDates) {
    Canvas c(params(true));
    c.clear({1, 1, 1, 1});
    c.text("page", {10, 50}, text::TextStyle{}, {0, 0, 0, 1});
    c.line({10, 60}, {100, 60}, render::LineStyle{});
    const auto three_pages = [&](const render::VectorParams& vp) {
        render::VectorDocument doc(vp);
        for (int k = 0; k < 3; ++k) {
            doc.add_page({c.draw_list(), c.font(), c.width(), c.height(), 100.0 + k, 80});
        }
        EXPECT_EQ(doc.pages(), 3);
        return doc.finish();
    };
    const std::string a = three_pages({}), b = three_pages({});
    EXPECT_EQ(a, b);
    EXPECT_EQ(a.find("CreationDate"), std::string::npos);
    EXPECT_EQ(a.find("ModDate"), std::string::npos);
    render::VectorParams dated_params;
    dated_params.creation_time = 0;
    const std::string dated = three_pages(dated_params);
    // cairo 1.16 writes the date without PDF's "D:" prefix, which readers take as well
    EXPECT_NE(dated.find("/CreationDate ("), std::string::npos);
    EXPECT_NE(dated.find("19700101000000"), std::string::npos);
    const std::filesystem::path f = temp_dir() / "three.pdf";
    std::ofstream(f, std::ios::binary) << a;
    const std::string cmd =
        "pdfinfo -f 1 -l 3 '" + f.string() + "' | grep -c 'Page.*size: *10[012] x 80 pts'";
    FILE* p = popen(cmd.c_str(), "r");
    ASSERT_NE(p, nullptr);
    char buf[16] = {};
    ASSERT_NE(fgets(buf, sizeof buf, p), nullptr);
    pclose(p);
    EXPECT_EQ(std::atoi(buf), 3);  // three pages, each of its own size
}

TEST(VectorDocument, SvgHoldsOnePage) {
    Canvas c(params(true));
    c.clear({1, 1, 1, 1});
    c.text("one", {10, 50}, text::TextStyle{}, {0, 0, 0, 1});
    render::VectorParams svg_params;
    svg_params.format = render::VectorFormat::svg;
    render::VectorDocument doc(svg_params);
    doc.add_page({c.draw_list(), c.font(), c.width(), c.height(), 120, 90});
    EXPECT_THROW(doc.add_page({c.draw_list(), c.font(), c.width(), c.height(), 120, 90}),
                 InvalidInput);
    const std::string svg = doc.finish();
    EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
    EXPECT_NE(svg.find("width=\"120pt\""), std::string::npos);
}

TEST(RecordingCanvas, RecordsButDoesNotDraw) {
    Canvas c(params(true));
    c.clear({1, 1, 1, 1});
    c.line({0, 0}, {10, 10}, render::LineStyle{});
    EXPECT_THROW((void)c.render(), Error);
    EXPECT_THROW(c.draw(), Error);
    EXPECT_THROW(c.context(), Error);
    EXPECT_EQ(c.width(), kW);
}

}  // namespace
}  // namespace phasespace

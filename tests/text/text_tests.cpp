#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <unistd.h>

#include <glm/glm.hpp>

#include "core/error.h"
#include "text/font.h"

namespace phasespace::text {
namespace {

/// Loading bakes ~300 distance fields; share one font across the tests.
const Font& font() {
    static const Font f = Font::load_default();
    return f;
}

TextStyle style(float size, HAlign h = HAlign::left, VAlign v = VAlign::baseline,
                bool vertical = false) {
    return TextStyle{.size_px = size, .halign = h, .valign = v, .vertical = vertical};
}

/// Bilinear sample of the atlas at uv (texel centres at (i + 0.5) / width), clamped at edges.
float sample_atlas(const Font& f, glm::vec2 uv) {
    const float x = uv.x * f.atlas_width() - 0.5f, y = uv.y * f.atlas_height() - 0.5f;
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const float fx = x - x0, fy = y - y0;
    const auto at = [&](int i, int j) {
        i = std::clamp(i, 0, f.atlas_width() - 1);
        j = std::clamp(j, 0, f.atlas_height() - 1);
        return f.atlas()[static_cast<std::size_t>(j) * f.atlas_width() + i] / 255.0f;
    };
    return (at(x0, y0) * (1 - fx) + at(x0 + 1, y0) * fx) * (1 - fy) +
           (at(x0, y0 + 1) * (1 - fx) + at(x0 + 1, y0 + 1) * fx) * fy;
}

/// Coverage image of the quads, computed as the GL text shader will: for every pixel centre in a
/// quad, interpolate uv, sample the atlas bilinearly, alpha = clamp(0.5 + (d - edge) * k, 0, 1).
struct Raster {
    int width, height;
    std::vector<float> alpha;

    Raster(const Font& f, const std::vector<GlyphQuad>& quads, int w, int h)
        : width(w), height(h), alpha(static_cast<std::size_t>(w) * h, 0.0f) {
        for (const GlyphQuad& q : quads) {
            const glm::vec2 lo =
                glm::min(glm::min(q.pos[0], q.pos[1]), glm::min(q.pos[2], q.pos[3]));
            const glm::vec2 hi =
                glm::max(glm::max(q.pos[0], q.pos[1]), glm::max(q.pos[2], q.pos[3]));
            const glm::vec2 across = q.pos[1] - q.pos[0], down = q.pos[3] - q.pos[0];
            for (int y = std::max(0, static_cast<int>(lo.y));
                 y < std::min(h, static_cast<int>(hi.y) + 1); ++y)
                for (int x = std::max(0, static_cast<int>(lo.x));
                     x < std::min(w, static_cast<int>(hi.x) + 1); ++x) {
                    const glm::vec2 d = glm::vec2{x + 0.5f, y + 0.5f} - q.pos[0];
                    const float s = glm::dot(d, across) / glm::dot(across, across);
                    const float t = glm::dot(d, down) / glm::dot(down, down);
                    if (s < 0 || s > 1 || t < 0 || t > 1) continue;
                    const glm::vec2 uv =
                        q.uv[0] + s * (q.uv[1] - q.uv[0]) + t * (q.uv[3] - q.uv[0]);
                    const float a = std::clamp(
                        0.5f + (sample_atlas(f, uv) - f.sdf_edge()) * f.sdf_px_per_unit(q.size_px),
                        0.0f, 1.0f);
                    float& out = alpha[static_cast<std::size_t>(y) * w + x];
                    out = std::max(out, a);
                }
        }
    }

    /// Box of the pixels (as unit squares) whose coverage is at least `threshold`.
    TextBox ink(float threshold = 0.5f) const {
        TextBox box{{1e9f, 1e9f}, {-1e9f, -1e9f}};
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x)
                if (alpha[static_cast<std::size_t>(y) * width + x] >= threshold) {
                    box.min = glm::min(box.min, glm::vec2(x, y));
                    box.max = glm::max(box.max, glm::vec2(x + 1, y + 1));
                }
        return box;
    }
};

void expect_box_near(const TextBox& a, const TextBox& b, float tolerance, const std::string& what) {
    EXPECT_NEAR(a.min.x, b.min.x, tolerance) << what;
    EXPECT_NEAR(a.min.y, b.min.y, tolerance) << what;
    EXPECT_NEAR(a.max.x, b.max.x, tolerance) << what;
    EXPECT_NEAR(a.max.y, b.max.y, tolerance) << what;
}

/// Whether the quad samples the atlas rectangle of `codepoint`.
bool quad_shows(const Font& f, const GlyphQuad& q, char32_t codepoint) {
    const auto r = f.atlas_rect(codepoint);
    return std::abs(q.uv[0].x * f.atlas_width() - r[0]) < 0.01f &&
           std::abs(q.uv[0].y * f.atlas_height() - r[1]) < 0.01f &&
           std::abs(q.uv[2].x * f.atlas_width() - (r[0] + r[2])) < 0.01f &&
           std::abs(q.uv[2].y * f.atlas_height() - (r[1] + r[3])) < 0.01f;
}

TEST(Font, MeasureOfHelloGrowsLinearlyWithSize) {
    const TextBox b12 = font().measure("Hello", {0, 0}, style(12));
    const TextBox b48 = font().measure("Hello", {0, 0}, style(48));
    EXPECT_GT(b12.width(), 20.0f);  // DejaVu "Hello" is about 2.4 em wide
    EXPECT_LT(b12.width(), 40.0f);
    EXPECT_NEAR(b48.width(), 4 * b12.width(), 1e-3f * b48.width());
    EXPECT_NEAR(b48.height(), 4 * b12.height(), 1e-3f * b48.height());
    EXPECT_NEAR(b48.min.y, 4 * b12.min.y, 1e-3f * b48.height())
        << "ink top scales about the baseline";
    EXPECT_NEAR(font().advance("Hello", 30), 2.5f * font().advance("Hello", 12), 1e-3f);
}

TEST(Font, KerningMakesAVNarrowerThanTheSeparateAdvances) {
    const float size = 40;
    const float separate = font().advance("A", size) + font().advance("V", size);
    EXPECT_LT(font().advance("AV", size), separate - 1.0f);
    EXPECT_LT(font().measure("AV", {0, 0}, style(size)).width(),
              font().measure("A V", {0, 0}, style(size)).width() - font().advance(" ", size));
    // No kerning between pairs that do not kern: "HH" is exactly two advances.
    EXPECT_FLOAT_EQ(font().advance("HH", size), 2 * font().advance("H", size));
}

TEST(Font, SubscriptGlyphsAreSmallerAndLowerThanTheBase) {
    const float size = 30;
    const auto base = font().layout("1", {0, 0}, style(size));
    const auto sub = font().layout("q_1", {0, 0}, style(size));
    const auto sup = font().layout("q^1", {0, 0}, style(size));
    ASSERT_EQ(base.size(), 1u);
    ASSERT_EQ(sub.size(), 2u);
    ASSERT_EQ(sup.size(), 2u);
    const float base_h = base[0].pos[3].y - base[0].pos[0].y;
    const float sub_h = sub[1].pos[3].y - sub[1].pos[0].y;
    EXPECT_NEAR(sub_h / base_h, 0.7f, 0.01f);
    EXPECT_FLOAT_EQ(sub[0].size_px, size);
    EXPECT_NEAR(sub[1].size_px, 0.7f * size, 1e-4f);
    EXPECT_GT(sub[1].pos[3].y, base[0].pos[3].y + 3.0f) << "subscript bottom lower";
    EXPECT_LT(sup[1].pos[0].y, base[0].pos[0].y - 3.0f) << "superscript top higher";
    EXPECT_GT(sub[1].pos[0].x, sub[0].pos[0].x) << "after the base";
    const TextBox q = font().measure("q", {0, 0}, style(size));
    const TextBox q1 = font().measure("q_1", {0, 0}, style(size));
    EXPECT_GT(q1.max.x, q.max.x + 0.3f * size);
    const TextBox group = font().measure("E_{kin}", {0, 0}, style(size));
    const TextBox single = font().measure("E_k", {0, 0}, style(size));
    EXPECT_GT(group.width(), single.width() + 0.5f * size) << "the group stays in the subscript";
    EXPECT_EQ(font().layout("E_{kin}x", {0, 0}, style(size)).size(), 5u);
}

TEST(Font, DotAddsInkCentredAboveQ) {
    const float size = 32;
    const TextBox q = font().measure("q", {10, 50}, style(size));
    const TextBox dotted = font().measure("\\dot{q}", {10, 50}, style(size));
    EXPECT_LT(dotted.min.y, q.min.y - 0.15f * size) << "dot ink above q";
    EXPECT_FLOAT_EQ(dotted.max.y, q.max.y);
    EXPECT_NEAR(dotted.min.x, q.min.x, 0.5f);
    EXPECT_NEAR(dotted.max.x, q.max.x, 0.5f);
    const auto quads = font().layout("\\dot{q}", {10, 50}, style(size));
    ASSERT_EQ(quads.size(), 2u);
    const float dot_centre = (quads[1].pos[0].x + quads[1].pos[1].x) / 2;
    EXPECT_NEAR(dot_centre, (q.min.x + q.max.x) / 2, 1.0f);
    EXPECT_EQ(font().advance("\\dot{q}", size), font().advance("q", size)) << "no extra advance";
    EXPECT_EQ(font().layout("\\dot q", {0, 0}, style(size)).size(), 2u);
}

TEST(Font, VerticalBoxIsTheHorizontalBoxRotatedCounterClockwise) {
    const glm::vec2 anchor{200, 300};
    for (const char* text : {"Hello", "E_{kin} (J)", "\\dot{q}"}) {
        const TextBox h = font().measure(text, anchor, style(20));
        const TextBox v =
            font().measure(text, anchor, style(20, HAlign::left, VAlign::baseline, true));
        EXPECT_NEAR(v.width(), h.height(), 1e-3f) << text;
        EXPECT_NEAR(v.height(), h.width(), 1e-3f) << text;
        // (dx, dy) -> (dy, -dx): the text reads upward, glyph tops point left.
        EXPECT_NEAR(v.min.x, anchor.x + (h.min.y - anchor.y), 1e-3f) << text;
        EXPECT_NEAR(v.max.y, anchor.y - (h.min.x - anchor.x), 1e-3f) << text;
    }
    const auto quads = font().layout("H", anchor, style(20, HAlign::left, VAlign::baseline, true));
    ASSERT_EQ(quads.size(), 1u);
    EXPECT_LT(quads[0].pos[1].y, quads[0].pos[0].y) << "reading direction is up";
    EXPECT_GT(quads[0].pos[3].x, quads[0].pos[0].x) << "glyph bottom is to the right";
}

TEST(Font, AnchorsPlaceTheBoxAsDocumented) {
    const glm::vec2 anchor{123.25f, 77.5f};
    const float size = 24;
    for (const char* text : {"Hello", "x", "\\omega_0 t", "gjpq", "AV"}) {
        const TextBox c = font().measure(text, anchor, style(size, HAlign::center, VAlign::middle));
        EXPECT_NEAR((c.min.x + c.max.x) / 2, anchor.x, 0.5f) << text;
        const TextBox l = font().measure(text, anchor, style(size, HAlign::left));
        const TextBox r = font().measure(text, anchor, style(size, HAlign::right));
        EXPECT_NEAR(l.min.x, anchor.x, 1e-3f) << text;
        EXPECT_NEAR(r.max.x, anchor.x, 1e-3f) << text;
        EXPECT_NEAR(l.width(), r.width(), 1e-3f) << text;
        const float base = l.min.y;
        const auto top = font().measure(text, anchor, style(size, HAlign::left, VAlign::top));
        const auto bottom = font().measure(text, anchor, style(size, HAlign::left, VAlign::bottom));
        const auto middle = font().measure(text, anchor, style(size, HAlign::left, VAlign::middle));
        EXPECT_NEAR(top.min.y - base, font().ascent(size), 1e-3f) << text;
        EXPECT_NEAR(bottom.min.y - base, font().descent(size), 1e-3f) << text;
        EXPECT_NEAR(middle.min.y - base, (font().ascent(size) + font().descent(size)) / 2, 1e-3f)
            << text;
        const TextBox vc =
            font().measure(text, anchor, style(size, HAlign::center, VAlign::middle, true));
        EXPECT_NEAR((vc.min.y + vc.max.y) / 2, anchor.y, 0.5f) << "vertical " << text;
    }
    EXPECT_GT(font().ascent(size), 0.9f * size);    // DejaVu: 0.928 em
    EXPECT_LT(font().descent(size), -0.2f * size);  // -0.236 em
}

TEST(Font, GreekGlyphsAreNotBlankInTheAtlas) {
    const std::pair<char32_t, int> glyphs[] = {{U'ω', 200}, {U'Ω', 200}, {U'α', 200}, {U'Δ', 200},
                                               {U'λ', 200}, {U'π', 200}, {U'∞', 150}, {U'≤', 150},
                                               {U'˙', 8}};  // minimum texels inside the outline
    for (const auto& [c, min_inside] : glyphs) {
        ASSERT_TRUE(font().has_glyph(c)) << static_cast<std::uint32_t>(c);
        const auto r = font().atlas_rect(c);
        ASSERT_GT(r[2], 0);
        int inside = 0;
        for (int y = r[1]; y < r[1] + r[3]; ++y)
            for (int x = r[0]; x < r[0] + r[2]; ++x)
                inside += font().atlas()[static_cast<std::size_t>(y) * font().atlas_width() + x] >
                          font().sdf_edge() * 255;
        EXPECT_GT(inside, min_inside) << static_cast<std::uint32_t>(c);
        // The padding ring is outside the glyph.
        EXPECT_LT(font().atlas()[static_cast<std::size_t>(r[1]) * font().atlas_width() + r[0]], 10);
    }
    EXPECT_NE(font().atlas_rect(U'ω'), font().atlas_rect(U'w'));
}

TEST(Font, SymbolNamesMapToTheirGlyphs) {
    const auto names = Font::symbol_names();
    EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
    for (const auto& [name, cp] : names) EXPECT_TRUE(font().has_glyph(cp)) << name;
    const auto q = font().layout("\\omega\\Delta\\lambda\\pi", {0, 0}, style(20));
    ASSERT_EQ(q.size(), 4u);
    EXPECT_TRUE(quad_shows(font(), q[0], U'ω'));
    EXPECT_TRUE(quad_shows(font(), q[1], U'Δ'));
    EXPECT_TRUE(quad_shows(font(), q[2], U'λ'));
    EXPECT_TRUE(quad_shows(font(), q[3], U'π'));
    EXPECT_FLOAT_EQ(font().advance("\\Delta t", 20), font().advance("Δt", 20))
        << "one space after a name is swallowed";
    EXPECT_FLOAT_EQ(font().advance("\\Delta\\ t", 20), font().advance("Δ t", 20));
}

TEST(Font, EscapesGiveTheLiteralCharacters) {
    const auto q = font().layout("\\\\\\_\\^\\{\\}", {0, 0}, style(20));
    ASSERT_EQ(q.size(), 5u);
    EXPECT_TRUE(quad_shows(font(), q[0], U'\\'));
    EXPECT_TRUE(quad_shows(font(), q[1], U'_'));
    EXPECT_TRUE(quad_shows(font(), q[2], U'^'));
    EXPECT_TRUE(quad_shows(font(), q[3], U'{'));
    EXPECT_TRUE(quad_shows(font(), q[4], U'}'));
    EXPECT_EQ(q[1].pos[0].y, font().layout("_", {0, 0}, style(20)).at(0).pos[0].y - 0)
        << "an escaped _ is not a subscript";
    const auto unknown = font().layout("\\foo", {0, 0}, style(20));
    ASSERT_EQ(unknown.size(), 4u) << "unknown commands are shown as typed";
    EXPECT_TRUE(quad_shows(font(), unknown[0], U'\\'));
    EXPECT_EQ(font().layout("{ab}", {0, 0}, style(20)).size(), 2u) << "braces only group";
}

TEST(Font, InvalidUtf8BecomesReplacementCharacters) {
    const std::string cases[] = {
        "\xff", "\xc3", "\xe2\x82", "\xc0\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80", "\x80"};
    for (const std::string& bad : cases) {
        const auto q = font().layout(bad, {0, 0}, style(20));
        ASSERT_GE(q.size(), 1u);
        for (const GlyphQuad& quad : q) EXPECT_TRUE(quad_shows(font(), quad, U'\uFFFD'));
    }
    const auto mixed = font().layout(
        "a\xff"
        "b",
        {0, 0}, style(20));
    ASSERT_EQ(mixed.size(), 3u);
    EXPECT_TRUE(quad_shows(font(), mixed[0], U'a'));
    EXPECT_TRUE(quad_shows(font(), mixed[1], U'\uFFFD'));
    EXPECT_TRUE(quad_shows(font(), mixed[2], U'b'));
    const auto cyrillic = font().layout("Ж", {0, 0}, style(20));  // valid, but not in the atlas
    ASSERT_EQ(cyrillic.size(), 1u);
    EXPECT_TRUE(quad_shows(font(), cyrillic[0], U'\uFFFD'));
}

TEST(Font, WhitespaceGivesNoQuadAndAnEmptyBoxAtTheAnchor) {
    EXPECT_TRUE(font().layout("  \t", {5, 6}, style(20)).empty());
    const TextBox b = font().measure(" ", {5, 6}, style(20, HAlign::center, VAlign::middle));
    EXPECT_EQ(b.min, glm::vec2(5, 6));
    EXPECT_EQ(b.max, glm::vec2(5, 6));
    EXPECT_TRUE(font().layout("", {0, 0}, style(20)).empty());
    EXPECT_GT(font().advance("a b", 20), font().advance("ab", 20));
}

TEST(Font, ArbitraryBytesAndDeepNestingNeverCrash) {
    std::mt19937 rng(12345);
    const std::string alphabet = "ab_^{}\\ dot\xce\xb1\xff\x80";
    for (int n = 0; n < 3000; ++n) {
        std::string s;
        const int length = static_cast<int>(rng() % 24);
        for (int i = 0; i < length; ++i) {
            s += (rng() % 4 == 0) ? static_cast<char>(rng() % 256)
                                  : alphabet[rng() % alphabet.size()];
        }
        const auto quads = font().layout(s, {50, 50}, style(16, HAlign::center, VAlign::middle));
        const TextBox box = font().measure(s, {50, 50}, style(16, HAlign::center, VAlign::middle));
        for (const GlyphQuad& q : quads) {
            for (const glm::vec2 uv : q.uv) {
                EXPECT_GE(uv.x, 0.0f);
                EXPECT_LE(uv.x, 1.0f);
                EXPECT_GE(uv.y, 0.0f);
                EXPECT_LE(uv.y, 1.0f);
            }
        }
        EXPECT_LE(box.min.x, box.max.x);
    }
    const std::string deep = std::string(100000, '{') + "x" + std::string(50000, '^') + "\\dot{";
    EXPECT_FALSE(font().layout(deep, {0, 0}, style(16)).empty());
}

TEST(Font, AtlasIsByteIdenticalAcrossLoads) {
    const Font a = Font::load_default();
    const Font b = Font::load_default();
    ASSERT_EQ(a.atlas_width(), b.atlas_width());
    ASSERT_EQ(a.atlas_height(), b.atlas_height());
    EXPECT_TRUE(std::ranges::equal(a.atlas(), b.atlas()));
    const Font from_file = Font::load(PHASESPACE_SOURCE_DIR "/assets/fonts/DejaVuSans.ttf");
    EXPECT_TRUE(std::ranges::equal(a.atlas(), from_file.atlas())) << "embedded = shipped file";
    EXPECT_EQ(a.atlas().size(), static_cast<std::size_t>(a.atlas_width()) * a.atlas_height());
}

TEST(Font, DefaultIsBakedOncePerProcessAndFileBakesAgree) {
    // The embedded font is baked once and shared: the second load is the same atlas memory.
    EXPECT_EQ(Font::load_default().atlas().data(), Font::load_default().atlas().data());
    // Files are baked on every load, their glyphs shared out over threads in whatever order
    // they finish: two bakes still give the same bytes.
    const Font a = Font::load(PHASESPACE_SOURCE_DIR "/assets/fonts/DejaVuSans.ttf");
    const Font b = Font::load(PHASESPACE_SOURCE_DIR "/assets/fonts/DejaVuSans.ttf");
    EXPECT_NE(a.atlas().data(), b.atlas().data());
    EXPECT_TRUE(std::ranges::equal(a.atlas(), b.atlas()));
    EXPECT_TRUE(std::ranges::equal(a.atlas(), Font::load_default().atlas()));
}

TEST(Font, SdfScaleFollowsTheTextSize) {
    EXPECT_NEAR(font().sdf_edge(), 0.5f, 0.01f);
    EXPECT_NEAR(font().sdf_px_per_unit(32), 2 * font().sdf_px_per_unit(16), 1e-4f);
    EXPECT_GT(font().sdf_px_per_unit(16), 1.0f);
}

TEST(Font, MissingOrInvalidFontFileThrowsNamingIt) {
    const auto message_of = [](const std::filesystem::path& path) -> std::string {
        try {
            Font::load(path);
        } catch (const Error& e) {
            return e.what();
        }
        return "no exception";
    };
    const std::string missing = message_of("/nonexistent/fonts/Missing.ttf");
    EXPECT_NE(missing.find("/nonexistent/fonts/Missing.ttf"), std::string::npos) << missing;
    const std::filesystem::path licence = PHASESPACE_SOURCE_DIR "/assets/fonts/LICENSE-DejaVu.txt";
    const std::string not_font = message_of(licence);
    EXPECT_NE(not_font.find("LICENSE-DejaVu.txt"), std::string::npos) << not_font;
    EXPECT_NE(not_font.find("not a"), std::string::npos) << not_font;
    // The real font cut short: the table directory points past the end.
    const std::filesystem::path cut = std::filesystem::temp_directory_path() /
                                      ("phasespace_cut_" + std::to_string(::getpid()) + ".ttf");
    {
        std::ifstream in(PHASESPACE_SOURCE_DIR "/assets/fonts/DejaVuSans.ttf", std::ios::binary);
        std::string bytes(4000, '\0');
        in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        std::ofstream(cut, std::ios::binary) << bytes;
    }
    const std::string truncated = message_of(cut);
    EXPECT_NE(truncated.find(cut.string()), std::string::npos) << truncated;
    std::filesystem::remove(cut);
    EXPECT_NE(message_of(std::filesystem::temp_directory_path()), "no exception");
}

/// The check the GL test repeats on GPU output: coverage drawn from the SDF quads has the ink box
/// measure() reports, within a pixel.
TEST(Font, RasterisedQuadsHaveTheInkBoxOfMeasure) {
    struct Case {
        const char* text;
        TextStyle style;
    };
    const Case cases[] = {
        {"Hello", style(14)},
        {"AV Wave", style(20, HAlign::center, VAlign::middle)},
        {"\\dot{q} = \\omega^2 q_1", style(24, HAlign::right, VAlign::top)},
        {"E_{kin} (J)", style(18, HAlign::center, VAlign::middle, true)},
        {"\\Delta t \\leq 0.5", style(32, HAlign::left, VAlign::bottom)},
        {"gjpq\xce\xb1", style(11)},
    };
    for (const Case& c : cases) {
        const glm::vec2 anchor{200.5f, 120.25f};
        const auto quads = font().layout(c.text, anchor, c.style);
        const TextBox expected = font().measure(c.text, anchor, c.style);
        const Raster raster(font(), quads, 400, 240);
        expect_box_near(raster.ink(), expected, 1.0f, c.text);
        // Padding really is padding: nothing is drawn more than a pixel outside the ink box.
        const TextBox faint = raster.ink(0.02f);
        expect_box_near(faint, expected, 1.5f, std::string("faint ") + c.text);
    }
}

}  // namespace
}  // namespace phasespace::text

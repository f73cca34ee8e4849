// The font atlas baked at build time (phasespace_bake_atlas, embedded as DejaVuSans.atlas):
// it equals a fresh run-time bake of the embedded font, Font::load_default() uses it, and a
// corrupt or mismatched blob is refused (and the font baked at run time instead).

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "embedded/font_atlas.h"
#include "embedded/fonts.h"
#include "text/font.h"
#include "text/font_impl.h"

namespace phasespace::text {
namespace {

using Impl = Font::Impl;

std::span<const unsigned char> embedded_font() { return embedded::fonts("DejaVuSans.ttf"); }
std::span<const std::uint8_t> embedded_blob() { return embedded::font_atlas("DejaVuSans.atlas"); }

/// CRC-32 (the PNG/zlib polynomial), bit by bit: an independent check of the blob's checksums.
std::uint32_t crc32(std::span<const std::uint8_t> bytes) {
    std::uint32_t c = 0xFFFFFFFFu;
    for (const std::uint8_t b : bytes) {
        c ^= b;
        for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    }
    return c ^ 0xFFFFFFFFu;
}

std::uint32_t le32(std::span<const std::uint8_t> b, std::size_t at) {
    return std::uint32_t{b[at]} | std::uint32_t{b[at + 1]} << 8 | std::uint32_t{b[at + 2]} << 16 |
           std::uint32_t{b[at + 3]} << 24;
}
void put_le32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) b[at + k] = static_cast<std::uint8_t>(v >> (8 * k));
}
std::uint32_t bits(float f) {
    std::uint32_t u = 0;
    std::memcpy(&u, &f, 4);
    return u;
}

constexpr std::size_t kHeader = 72;  // payload offset; header fields at the offsets below
constexpr std::size_t kPayloadCrcAt = 60;
constexpr std::size_t kGlyphsAt = kHeader + 36;  // after the 9 payload scalars
constexpr std::size_t kGlyphBytes = 13 * 4;

/// Re-seals a modified payload with a correct checksum, so the structure checks are reached.
void reseal(std::vector<std::uint8_t>& blob) {
    put_le32(blob, kPayloadCrcAt, crc32(std::span<const std::uint8_t>(blob).subspan(kHeader)));
}

std::string refusal(std::span<const std::uint8_t> blob,
                    std::span<const unsigned char> font = embedded_font()) {
    Impl impl;
    return detail::read_atlas_blob(impl, blob, font);
}

std::vector<std::uint8_t> copy_of_blob() {
    return {embedded_blob().begin(), embedded_blob().end()};
}

void expect_same_font(const Impl& a, const Impl& b) {
    EXPECT_EQ(bits(a.unit_px), bits(b.unit_px));
    EXPECT_EQ(a.ascent, b.ascent);
    EXPECT_EQ(a.descent, b.descent);
    EXPECT_EQ(a.fallback, b.fallback);
    EXPECT_EQ(a.dot, b.dot);
    EXPECT_EQ(a.atlas_width, b.atlas_width);
    EXPECT_EQ(a.atlas_height, b.atlas_height);
    ASSERT_EQ(a.glyphs.size(), b.glyphs.size());
    for (std::size_t s = 0; s < a.glyphs.size(); ++s) {
        EXPECT_TRUE(a.glyphs[s] == b.glyphs[s]) << "glyph slot " << s;
    }
    using Map = std::map<char32_t, int>;
    EXPECT_EQ(Map(a.slot_of.begin(), a.slot_of.end()), Map(b.slot_of.begin(), b.slot_of.end()));
    ASSERT_EQ(a.atlas.size(), b.atlas.size());
    EXPECT_TRUE(std::ranges::equal(a.atlas, b.atlas)) << "atlas bytes";
}

TEST(FontAtlas, EmbeddedBlobEqualsAFreshRunTimeBake) {
    Impl fresh;
    fresh.build(embedded_font().data(), "embedded");
    EXPECT_FALSE(fresh.prebuilt);
    Impl read;
    ASSERT_EQ(detail::read_atlas_blob(read, embedded_blob(), embedded_font()), "");
    EXPECT_TRUE(read.prebuilt);
    expect_same_font(fresh, read);
    // The atlas is used in place, not copied.
    EXPECT_GE(read.atlas.data(), embedded_blob().data());
    EXPECT_LE(read.atlas.data() + read.atlas.size(),
              embedded_blob().data() + embedded_blob().size());
    // Writing the fresh bake gives the embedded blob byte for byte.
    const std::vector<std::uint8_t> rewritten = detail::write_atlas_blob(fresh, embedded_font());
    EXPECT_TRUE(std::ranges::equal(rewritten, embedded_blob()));
    // Sanity of what was baked: a real atlas, every glyph of the set that DejaVu has.
    EXPECT_EQ(read.atlas_width, 1024);
    EXPECT_GT(read.atlas_height, 100);
    std::size_t in_font = 0;
    for (const char32_t cp : detail::glyph_set()) {
        in_font += stbtt_FindGlyphIndex(&read.info, static_cast<int>(cp)) != 0 ? 1 : 0;
    }
    EXPECT_GT(in_font, 280u);
    EXPECT_EQ(read.slot_of.size(), in_font);
    EXPECT_TRUE(read.slot_of.contains(U'Ω') && read.slot_of.contains(U'\uFFFD'));
}

TEST(FontAtlas, HeaderNamesTheFontAndTheBakeParameters) {
    // Read field by field here, not with read_atlas_blob.
    const std::span<const std::uint8_t> blob = embedded_blob();
    ASSERT_GT(blob.size(), kHeader);
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(blob.data()), 8),
              std::string("PSATLAS\0", 8));
    EXPECT_EQ(le32(blob, 8), 1u);        // version
    EXPECT_EQ(le32(blob, 12), kHeader);  // header bytes
    EXPECT_EQ(le32(blob, 16) | std::uint64_t{le32(blob, 20)} << 32, embedded_font().size());
    EXPECT_EQ(le32(blob, 24), crc32(embedded_font()));
    EXPECT_EQ(le32(blob, 32), bits(48.0f));            // em px
    EXPECT_EQ(le32(blob, 36), 7u);                     // padding
    EXPECT_EQ(le32(blob, 40), 128u);                   // on-edge value
    EXPECT_EQ(le32(blob, 44), bits(128.0f / 7));       // distance per texel
    EXPECT_EQ(le32(blob, 48), 1024u);                  // atlas width
    EXPECT_EQ(le32(blob, 52), 1u);                     // gap
    EXPECT_EQ(le32(blob, 56), blob.size() - kHeader);  // payload bytes
    EXPECT_EQ(le32(blob, kPayloadCrcAt), crc32(blob.subspan(kHeader)));
    // The payload's atlas is its last width x height bytes.
    const std::uint32_t w = le32(blob, kHeader + 20), h = le32(blob, kHeader + 24);
    const std::uint32_t glyphs = le32(blob, kHeader + 28), points = le32(blob, kHeader + 32);
    EXPECT_EQ(blob.size(), kGlyphsAt + glyphs * kGlyphBytes + points * 8 + std::size_t{w} * h);
}

TEST(FontAtlas, DefaultFontUsesTheBuildTimeAtlasAndFilesBakeAtLoad) {
    const Font embedded = Font::load_default();
    EXPECT_TRUE(embedded.atlas_prebuilt());
    EXPECT_GE(embedded.atlas().data(), embedded_blob().data());
    EXPECT_LT(embedded.atlas().data(), embedded_blob().data() + embedded_blob().size());
    const Font file = Font::load(PHASESPACE_SOURCE_DIR "/assets/fonts/DejaVuSans.ttf");
    EXPECT_FALSE(file.atlas_prebuilt());
    // Through the public interface too: same atlas, rectangles and layout.
    ASSERT_EQ(embedded.atlas_height(), file.atlas_height());
    EXPECT_TRUE(std::ranges::equal(embedded.atlas(), file.atlas()));
    std::string every;
    for (const char32_t cp : detail::glyph_set()) {
        EXPECT_EQ(embedded.atlas_rect(cp), file.atlas_rect(cp)) << static_cast<std::uint32_t>(cp);
        EXPECT_EQ(embedded.has_glyph(cp), file.has_glyph(cp));
        if (cp < 0x80) every += static_cast<char>(cp);
    }
    every += "\\alpha\\Omega x_1^2 \\dot{q} \xE2\x88\x87\xE2\x84\x8F";
    EXPECT_EQ(embedded.advance(every, 17), file.advance(every, 17));
    const auto a = embedded.layout(every, {10, 20}, {});
    const auto b = file.layout(every, {10, 20}, {});
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t q = 0; q < a.size(); ++q) {
        for (int k = 0; k < 4; ++k) {
            EXPECT_EQ(a[q].pos[k], b[q].pos[k]);
            EXPECT_EQ(a[q].uv[k], b[q].uv[k]);
        }
    }
}

TEST(FontAtlas, CorruptOrMismatchedBlobsAreRefusedSayingWhy) {
    const auto with = [](auto change) {
        std::vector<std::uint8_t> blob = copy_of_blob();
        change(blob);
        return blob;
    };
    const auto contains = [](const std::string& why, const std::string& what) {
        return why.find(what) != std::string::npos;
    };
    EXPECT_EQ(refusal(embedded_blob()), "");
    EXPECT_TRUE(contains(refusal({}), "too short")) << refusal({});
    EXPECT_TRUE(contains(refusal(embedded_blob().first(71)), "too short"));
    EXPECT_TRUE(contains(refusal(with([](auto& b) { b[0] = 'X'; })), "not an atlas blob"));
    const std::string version = refusal(with([](auto& b) { put_le32(b, 8, 2); }));
    EXPECT_TRUE(contains(version, "format version 2")) << version;
    // Another font: the same bytes with one changed, or cut short.
    std::vector<unsigned char> other(embedded_font().begin(), embedded_font().end());
    other[other.size() / 2] ^= 1;
    EXPECT_TRUE(contains(refusal(embedded_blob(), other), "another font"));
    EXPECT_TRUE(contains(refusal(embedded_blob(), embedded_font().first(1000)), "another font"));
    EXPECT_TRUE(
        contains(refusal(with([](auto& b) { put_le32(b, 28, le32(b, 28) ^ 1); })), "glyph set"));
    for (const std::size_t field : {32u, 36u, 40u, 44u, 48u, 52u}) {
        const std::string why = refusal(with([&](auto& b) { b[field] ^= 1; }));
        EXPECT_TRUE(contains(why, "other parameters")) << field << ": " << why;
    }
    // One flipped atlas byte, and a truncated or extended payload.
    EXPECT_TRUE(contains(refusal(with([](auto& b) { b[b.size() - 5000] ^= 0x40; })), "checksum"));
    EXPECT_TRUE(contains(refusal(embedded_blob().first(embedded_blob().size() - 1)), "size"));
    EXPECT_TRUE(contains(refusal(with([](auto& b) { b.push_back(0); })), "size"));
    // Resealed with a right checksum, the structure is still checked.
    const auto sealed = [&](auto change) {
        return refusal(with([&](auto& b) {
            change(b);
            reseal(b);
        }));
    };
    EXPECT_EQ(sealed([](auto&) {}), "");
    EXPECT_TRUE(contains(sealed([](auto& b) { put_le32(b, kHeader + 24, 9999); }), "size"));
    EXPECT_TRUE(contains(
        sealed([](auto& b) { put_le32(b, kHeader + 28, le32(b, kHeader + 28) + 1); }), "counts"));
    EXPECT_TRUE(contains(sealed([](auto& b) { put_le32(b, kHeader + 12, 100000); }), "slot"));
    // A glyph with ink (after .notdef, slot 0) moved out of the atlas, or made nonsense.
    const std::vector<std::uint8_t> blob = copy_of_blob();
    std::size_t inked = 0;
    for (std::size_t g = 1; g < le32(blob, kHeader + 28); ++g) {
        if (le32(blob, kGlyphsAt + g * kGlyphBytes + 12 * 4) == 1) {
            inked = g;
            break;
        }
    }
    ASSERT_GT(inked, 0u);
    const std::size_t at = kGlyphsAt + inked * kGlyphBytes;
    EXPECT_TRUE(contains(sealed([&](auto& b) { put_le32(b, at + 4, 1020); }), "outside the atlas"));
    EXPECT_TRUE(contains(sealed([&](auto& b) { put_le32(b, at + 8, 0xFFFFFFF0u); }), "outside"));
    EXPECT_TRUE(contains(sealed([&](auto& b) { put_le32(b, at, 0x7FFFFFFF); }), "bad glyph"));
    EXPECT_TRUE(contains(sealed([&](auto& b) { put_le32(b, at + 48, 2); }), "bad glyph"));
    // The code point map must ascend and name real slots.
    const std::size_t map_at = kGlyphsAt + le32(blob, kHeader + 28) * kGlyphBytes;
    EXPECT_TRUE(contains(sealed([&](auto& b) { put_le32(b, map_at + 4, 0xFFFFu); }), "map"));
    EXPECT_TRUE(contains(sealed([&](auto& b) { put_le32(b, map_at + 8, 0); }), "map"));
}

TEST(FontAtlas, RefusedBlobFallsBackToARunTimeBake) {
    std::vector<std::uint8_t> corrupt = copy_of_blob();
    corrupt[corrupt.size() / 2] ^= 0xFF;
    const auto baked = detail::read_or_bake(corrupt, embedded_font(), "embedded");
    EXPECT_FALSE(baked->prebuilt);
    const auto read = detail::read_or_bake(embedded_blob(), embedded_font(), "embedded");
    EXPECT_TRUE(read->prebuilt);
    expect_same_font(*baked, *read);
}

}  // namespace
}  // namespace phasespace::text

// The SDF atlas bake (shared by Font at run time and the build-time generator bake_atlas.cpp)
// and the atlas blob that carries a build-time bake into the binary (layout in font_impl.h).

#include <libdeflate.h>

#include <algorithm>
#include <cstring>
#include <system_error>
#include <unordered_map>

#include "core/error.h"
#include "core/parallel.h"
#include "text/font_impl.h"

namespace phasespace::text {
namespace detail {

std::vector<char32_t> glyph_set() {
    std::vector<char32_t> set;
    for (char32_t c = 0x20; c <= 0x7E; ++c) set.push_back(c);
    for (char32_t c = 0xA0; c <= 0xFF; ++c) set.push_back(c);  // Latin-1 letters and signs
    for (char32_t c = 0x391; c <= 0x3A9; ++c) {
        if (c != 0x3A2) set.push_back(c);  // Greek capitals (0x3A2 is unassigned)
    }
    for (char32_t c = 0x3B1; c <= 0x3C9; ++c) set.push_back(c);  // Greek small, with final ς
    for (char32_t c : {U'ϑ', U'ϕ', U'ϵ', U'ϱ', U'ϖ'}) set.push_back(c);
    for (char32_t c :
         {U'\u02D9', U'\u0307', U'−', U'∓', U'⋅', U'∙', U'≤', U'≥', U'≈', U'≠', U'≡', U'∝',
          U'∼',      U'∞',      U'∂', U'∇', U'√', U'∫', U'∮', U'∑', U'∏', U'∆', U'→', U'←',
          U'↔',      U'⇒',      U'↦', U'′', U'″', U'ℏ', U'ℓ', U'∈', U'∀', U'∃', U'…', U'–',
          U'—',      U'‘',      U'’', U'“', U'”', U'‖', U'⟨', U'⟩', U'†', U'•', U'€', U'\uFFFD'}) {
        set.push_back(c);
    }
    return set;
}

}  // namespace detail

using namespace detail;

namespace {

/// One slot per distinct font glyph, in glyph-set order, .notdef (index 0) first, with its
/// metrics; the code point map, the fallback and the dot accent's slot.
void collect_glyphs(Font::Impl& f) {
    std::unordered_map<int, int> slot_of_index;
    const auto add = [&](int index) {
        const auto [it, inserted] = slot_of_index.emplace(index, static_cast<int>(f.glyphs.size()));
        if (inserted) {
            Font::Impl::Glyph g;
            g.index = index;
            int lsb = 0;
            stbtt_GetGlyphHMetrics(&f.info, index, &g.advance, &lsb);
            g.ink = stbtt_GetGlyphBox(&f.info, index, &g.x0, &g.y0, &g.x1, &g.y1) != 0 &&
                    !stbtt_IsGlyphEmpty(&f.info, index);
            f.glyphs.push_back(g);
        }
        return it->second;
    };
    add(0);
    for (char32_t cp : glyph_set()) {
        const int index = stbtt_FindGlyphIndex(&f.info, static_cast<int>(cp));
        if (index != 0) f.slot_of.emplace(cp, add(index));
    }
    if (f.slot_of.contains(kReplacement)) {
        f.fallback = f.slot_of.at(kReplacement);
    } else if (f.slot_of.contains(U'?')) {
        f.fallback = f.slot_of.at(U'?');
    }
    f.dot = f.slot_of.contains(kDotAbove) ? f.slot_of.at(kDotAbove) : f.slot(U'.');
}

/// Each inked glyph's distance field (its size and offset go into the glyph); a glyph whose
/// field stb_truetype cannot make loses its ink.
std::vector<std::vector<std::uint8_t>> bake_fields(Font::Impl& f) {
    const float scale = kAtlasEmPx * f.unit_px;
    std::vector<std::vector<std::uint8_t>> fields(f.glyphs.size());
    auto bake = [&](std::size_t s) {
        Font::Impl::Glyph& g = f.glyphs[s];
        if (!g.ink) return;
        int w = 0, h = 0, xoff = 0, yoff = 0;
        unsigned char* field = stbtt_GetGlyphSDF(&f.info, scale, g.index, kPadding, kOnEdge,
                                                 kDistPerTexel, &w, &h, &xoff, &yoff);
        if (field == nullptr) {
            g.ink = false;
            return;
        }
        fields[s].assign(field, field + static_cast<std::size_t>(w) * h);
        stbtt_FreeSDF(field, nullptr);
        g.width = w, g.height = h, g.xoff = xoff, g.yoff = yoff;
    };
    // Each glyph's field is computed on its own (stb_truetype only reads the font), so the
    // glyphs are shared out over the cores; each lands in its own slot, so the atlas is the
    // same whatever the thread count (and the calling thread bakes alone if none can start).
    core::parallel_for(f.glyphs.size(), 0, bake);
    return fields;
}

/// Deterministic shelf packing: tallest first, ties in slot order; sets each glyph's place
/// and the atlas height (a multiple of 4).
void pack_shelves(Font::Impl& f) {
    std::vector<int> order(f.glyphs.size());
    for (std::size_t s = 0; s < order.size(); ++s) order[s] = static_cast<int>(s);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return f.glyphs[a].height > f.glyphs[b].height; });
    int x = kGap, y = kGap, shelf = 0;
    for (int s : order) {
        Font::Impl::Glyph& g = f.glyphs[s];
        if (g.width == 0) continue;
        if (x + g.width + kGap > f.atlas_width) {
            x = kGap, y += shelf + kGap, shelf = 0;
        }
        g.atlas_x = x, g.atlas_y = y;
        x += g.width + kGap;
        shelf = std::max(shelf, g.height);
    }
    f.atlas_height = (y + shelf + kGap + 3) / 4 * 4;
}

/// The atlas the font owns, with every field copied to its glyph's place.
void fill_atlas(Font::Impl& f, const std::vector<std::vector<std::uint8_t>>& fields) {
    f.atlas_owned.assign(static_cast<std::size_t>(f.atlas_width) * f.atlas_height, 0);
    for (std::size_t s = 0; s < f.glyphs.size(); ++s) {
        const Font::Impl::Glyph& g = f.glyphs[s];
        for (int row = 0; row < g.height; ++row) {
            std::memcpy(&f.atlas_owned[static_cast<std::size_t>(g.atlas_y + row) * f.atlas_width +
                                       g.atlas_x],
                        &fields[s][static_cast<std::size_t>(row) * g.width],
                        static_cast<std::size_t>(g.width));
        }
    }
    f.atlas = f.atlas_owned;
}

}  // namespace

void Font::Impl::build(const unsigned char* data, const std::string& name) {
    const int offset = stbtt_GetFontOffsetForIndex(data, 0);
    if (offset < 0 || stbtt_InitFont(&info, data, offset) == 0) {
        throw ReadError("cannot load font '" + name + "': not a usable TrueType font");
    }
    unit_px = stbtt_ScaleForMappingEmToPixels(&info, 1.0f);
    int line_gap = 0;
    stbtt_GetFontVMetrics(&info, &ascent, &descent, &line_gap);
    collect_glyphs(*this);
    const std::vector<std::vector<std::uint8_t>> fields = bake_fields(*this);
    pack_shelves(*this);
    fill_atlas(*this, fields);
    prebuilt = false;
}

namespace detail {
namespace {

constexpr char kMagic[8] = {'P', 'S', 'A', 'T', 'L', 'A', 'S', '\0'};
constexpr std::size_t kHeaderBytes = 72;
constexpr std::size_t kGlyphFields = 13;

std::uint32_t crc32_of(std::span<const std::uint8_t> bytes) {
    return libdeflate_crc32(0, bytes.data(), bytes.size());
}

std::uint32_t float_bits(float f) {
    std::uint32_t u = 0;
    std::memcpy(&u, &f, sizeof u);
    return u;
}

std::uint32_t glyph_set_crc() {
    std::vector<std::uint8_t> bytes;
    for (const char32_t cp : glyph_set()) {
        for (int b = 0; b < 4; ++b) bytes.push_back(static_cast<std::uint8_t>(cp >> (8 * b)));
    }
    return crc32_of(bytes);
}

/// Little-endian writer.
struct Writer {
    std::vector<std::uint8_t> out;
    void u32(std::uint32_t v) {
        for (int b = 0; b < 4; ++b) out.push_back(static_cast<std::uint8_t>(v >> (8 * b)));
    }
    void i32(int v) { u32(static_cast<std::uint32_t>(v)); }
    void u64(std::uint64_t v) {
        u32(static_cast<std::uint32_t>(v));
        u32(static_cast<std::uint32_t>(v >> 32));
    }
    void f32(float f) { u32(float_bits(f)); }
};

/// Little-endian reader over a span; reading past the end sets `short_read` and gives 0.
struct Reader {
    std::span<const std::uint8_t> in;
    std::size_t at = 0;
    bool short_read = false;
    std::uint32_t u32() {
        if (in.size() - at < 4) {
            short_read = true;
            at = in.size();
            return 0;
        }
        std::uint32_t v = 0;
        for (int b = 0; b < 4; ++b) v |= std::uint32_t{in[at + b]} << (8 * b);
        at += 4;
        return v;
    }
    int i32() { return static_cast<int>(u32()); }
    std::uint64_t u64() {
        const std::uint64_t lo = u32();
        return lo | (std::uint64_t{u32()} << 32);
    }
    float f32() {
        const std::uint32_t u = u32();
        float f = 0;
        std::memcpy(&f, &u, sizeof f);
        return f;
    }
};

/// The header this build writes and accepts for `font`, without the payload fields.
void write_header(Writer& w, std::span<const unsigned char> font, std::uint32_t payload_bytes,
                  std::uint32_t payload_crc) {
    w.out.insert(w.out.end(), std::begin(kMagic), std::end(kMagic));
    w.u32(kAtlasBlobVersion);
    w.u32(kHeaderBytes);
    w.u64(font.size());
    w.u32(crc32_of(font));
    w.u32(glyph_set_crc());
    w.f32(kAtlasEmPx);
    w.u32(kPadding);
    w.u32(kOnEdge);
    w.f32(kDistPerTexel);
    w.u32(kAtlasWidth);
    w.u32(kGap);
    w.u32(payload_bytes);
    w.u32(payload_crc);
    w.u64(0);
}

}  // namespace

std::vector<std::uint8_t> write_atlas_blob(const Font::Impl& baked,
                                           std::span<const unsigned char> font) {
    Writer p;
    p.f32(baked.unit_px);
    p.i32(baked.ascent);
    p.i32(baked.descent);
    p.i32(baked.fallback);
    p.i32(baked.dot);
    p.i32(baked.atlas_width);
    p.i32(baked.atlas_height);
    p.u32(static_cast<std::uint32_t>(baked.glyphs.size()));
    p.u32(static_cast<std::uint32_t>(baked.slot_of.size()));
    for (const Font::Impl::Glyph& g : baked.glyphs) {
        for (const int v : {g.index, g.atlas_x, g.atlas_y, g.width, g.height, g.xoff, g.yoff,
                            g.advance, g.x0, g.y0, g.x1, g.y1, g.ink ? 1 : 0}) {
            p.i32(v);
        }
    }
    std::vector<std::pair<char32_t, int>> map(baked.slot_of.begin(), baked.slot_of.end());
    std::sort(map.begin(), map.end());
    for (const auto& [cp, slot] : map) {
        p.u32(static_cast<std::uint32_t>(cp));
        p.i32(slot);
    }
    p.out.insert(p.out.end(), baked.atlas.begin(), baked.atlas.end());
    Writer blob;
    write_header(blob, font, static_cast<std::uint32_t>(p.out.size()), crc32_of(p.out));
    blob.out.insert(blob.out.end(), p.out.begin(), p.out.end());
    return blob.out;
}

std::string read_atlas_blob(Font::Impl& impl, std::span<const std::uint8_t> blob,
                            std::span<const unsigned char> font) {
    if (blob.size() < kHeaderBytes) return "too short for its header";
    if (std::memcmp(blob.data(), kMagic, sizeof kMagic) != 0) return "not an atlas blob";
    Reader h{blob.first(kHeaderBytes), sizeof kMagic};
    if (const std::uint32_t v = h.u32(); v != kAtlasBlobVersion) {
        return "format version " + std::to_string(v) + ", this build reads " +
               std::to_string(kAtlasBlobVersion);
    }
    if (h.u32() != kHeaderBytes) return "wrong header size";
    if (h.u64() != font.size() || h.u32() != crc32_of(font)) return "baked from another font";
    if (h.u32() != glyph_set_crc()) return "baked for another glyph set";
    if (h.u32() != float_bits(kAtlasEmPx) || h.u32() != kPadding || h.u32() != kOnEdge ||
        h.u32() != float_bits(kDistPerTexel) || h.u32() != kAtlasWidth || h.u32() != kGap) {
        return "baked with other parameters";
    }
    const std::uint32_t payload_bytes = h.u32(), payload_crc = h.u32();
    if (h.u64() != 0) return "unknown header fields";
    const std::span<const std::uint8_t> payload = blob.subspan(kHeaderBytes);
    if (payload.size() != payload_bytes) return "payload size does not match its header";
    if (crc32_of(payload) != payload_crc) return "payload checksum mismatch (corrupt)";

    const int offset = stbtt_GetFontOffsetForIndex(font.data(), 0);
    if (offset < 0 || stbtt_InitFont(&impl.info, font.data(), offset) == 0) {
        return "the font is not a usable TrueType font";
    }
    Reader r{payload};
    impl.unit_px = r.f32();
    impl.ascent = r.i32();
    impl.descent = r.i32();
    impl.fallback = r.i32();
    impl.dot = r.i32();
    impl.atlas_width = r.i32();
    impl.atlas_height = r.i32();
    const std::uint32_t glyph_count = r.u32(), map_count = r.u32();
    if (r.short_read) return "truncated payload";
    if (impl.atlas_width != kAtlasWidth || impl.atlas_height <= 0 ||
        impl.atlas_height > (1 << 16)) {
        return "bad atlas size";
    }
    const std::size_t atlas_bytes = std::size_t(impl.atlas_width) * std::size_t(impl.atlas_height);
    const std::size_t expected = r.at + std::size_t{glyph_count} * kGlyphFields * 4 +
                                 std::size_t{map_count} * 8 + atlas_bytes;
    if (glyph_count == 0 || glyph_count > (1u << 16) || map_count > (1u << 20) ||
        payload.size() != expected) {
        return "payload size does not match its counts";
    }
    const int glyphs_in_font = impl.info.numGlyphs;
    impl.glyphs.resize(glyph_count);
    for (Font::Impl::Glyph& g : impl.glyphs) {
        g.index = r.i32(), g.atlas_x = r.i32(), g.atlas_y = r.i32();
        g.width = r.i32(), g.height = r.i32(), g.xoff = r.i32(), g.yoff = r.i32();
        g.advance = r.i32(), g.x0 = r.i32(), g.y0 = r.i32(), g.x1 = r.i32(), g.y1 = r.i32();
        const int ink = r.i32();
        g.ink = ink == 1;
        if (g.index < 0 || g.index >= glyphs_in_font || (ink != 0 && ink != 1)) {
            return "bad glyph";
        }
        if (g.width < 0 || g.height < 0 || (g.width > 0 && !g.ink) || g.atlas_x < 0 ||
            g.atlas_y < 0 || g.atlas_x > impl.atlas_width - g.width ||
            g.atlas_y > impl.atlas_height - g.height) {
            return "glyph rectangle outside the atlas";
        }
    }
    const auto slot_ok = [&](int s) { return s >= 0 && s < static_cast<int>(glyph_count); };
    if (!slot_ok(impl.fallback) || !slot_ok(impl.dot)) return "bad fallback or dot slot";
    impl.slot_of.clear();
    impl.slot_of.reserve(map_count);
    std::uint32_t previous = 0;
    for (std::uint32_t i = 0; i < map_count; ++i) {
        const std::uint32_t cp = r.u32();
        const int slot = r.i32();
        if ((i > 0 && cp <= previous) || cp > 0x10FFFF || !slot_ok(slot)) {
            return "bad code point map";
        }
        previous = cp;
        impl.slot_of.emplace(static_cast<char32_t>(cp), slot);
    }
    impl.atlas = payload.subspan(r.at, atlas_bytes);
    impl.atlas_owned.clear();
    impl.prebuilt = true;
    return {};
}

std::shared_ptr<const Font::Impl> read_or_bake(std::span<const std::uint8_t> blob,
                                               std::span<const unsigned char> font,
                                               const std::string& name) {
    auto impl = std::make_shared<Font::Impl>();
    if (!read_atlas_blob(*impl, blob, font).empty()) {
        impl = std::make_shared<Font::Impl>();
        impl->build(font.data(), name);
    }
    return impl;
}

}  // namespace detail
}  // namespace phasespace::text

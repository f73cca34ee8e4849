#include "text/font.h"
#include "core/bounded_read.h"
#include "core/text.h"

#include <stb_truetype.h>

#include <glm/common.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

#include "core/error.h"
#include "embedded/font_atlas.h"
#include "embedded/fonts.h"
#include "text/font_impl.h"

namespace phasespace::text {
using namespace detail;
namespace {

constexpr float kScriptScale = 0.7f;  ///< size of a sub/superscript relative to its base
constexpr float kSubShift = 0.2f;     ///< subscript baseline drop, in em of the base
constexpr float kSupShift = 0.38f;    ///< superscript baseline rise, in em of the base
constexpr float kDotGap = 0.08f;      ///< gap between a glyph's ink top and its dot, in em

constexpr std::pair<std::string_view, char32_t> kSymbols[] = {
    {"Delta", U'Δ'},      {"Gamma", U'Γ'},    {"Lambda", U'Λ'},     {"Omega", U'Ω'},
    {"Phi", U'Φ'},        {"Pi", U'Π'},       {"Psi", U'Ψ'},        {"Sigma", U'Σ'},
    {"Theta", U'Θ'},      {"Upsilon", U'Υ'},  {"Xi", U'Ξ'},         {"alpha", U'α'},
    {"approx", U'≈'},     {"beta", U'β'},     {"cdot", U'⋅'},       {"chi", U'χ'},
    {"deg", U'°'},        {"delta", U'δ'},    {"ell", U'ℓ'},        {"epsilon", U'ϵ'},
    {"equiv", U'≡'},      {"eta", U'η'},      {"gamma", U'γ'},      {"ge", U'≥'},
    {"geq", U'≥'},        {"hbar", U'ℏ'},     {"in", U'∈'},         {"infty", U'∞'},
    {"int", U'∫'},        {"iota", U'ι'},     {"kappa", U'κ'},      {"lambda", U'λ'},
    {"langle", U'⟨'},     {"ldots", U'…'},    {"le", U'≤'},         {"leftarrow", U'←'},
    {"leq", U'≤'},        {"mapsto", U'↦'},   {"minus", U'−'},      {"mp", U'∓'},
    {"mu", U'μ'},         {"nabla", U'∇'},    {"neq", U'≠'},        {"nu", U'ν'},
    {"omega", U'ω'},      {"omicron", U'ο'},  {"partial", U'∂'},    {"phi", U'ϕ'},
    {"pi", U'π'},         {"pm", U'±'},       {"prime", U'′'},      {"prod", U'∏'},
    {"propto", U'∝'},     {"psi", U'ψ'},      {"rangle", U'⟩'},     {"rho", U'ρ'},
    {"rightarrow", U'→'}, {"sigma", U'σ'},    {"sim", U'∼'},        {"sqrt", U'√'},
    {"sum", U'∑'},        {"tau", U'τ'},      {"theta", U'θ'},      {"times", U'×'},
    {"to", U'→'},         {"upsilon", U'υ'},  {"varepsilon", U'ε'}, {"varphi", U'φ'},
    {"varrho", U'ϱ'},     {"vartheta", U'ϑ'}, {"xi", U'ξ'},         {"zeta", U'ζ'},
};

/// Decodes UTF-8; each invalid, overlong, surrogate or truncated sequence becomes one U+FFFD.
std::vector<char32_t> decode_utf8(std::string_view text) {
    std::vector<char32_t> out;
    out.reserve(text.size());
    while (!text.empty()) {
        const Utf8Char c = decode_utf8_char(text);
        out.push_back(c.valid ? c.code_point : kReplacement);
        text.remove_prefix(c.length);
    }
    return out;
}

std::uint32_t be32(const unsigned char* p) {
    return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
           std::uint32_t{p[3]};
}

/// Why `bytes` cannot be handed to stb_truetype (which trusts offsets), or "" if it can.
std::string font_problem(std::span<const unsigned char> bytes) {
    if (bytes.size() < 16) return "not a TrueType/OpenType font (too short)";
    const std::uint32_t tag = be32(bytes.data());
    std::size_t start = 0;
    if (tag == 0x74746366) {  // 'ttcf': a collection; use its first font
        if (bytes.size() < 16) return "truncated font collection";
        start = be32(bytes.data() + 12);
        if (start > bytes.size() - 12) return "truncated font collection";
    } else if (tag != 0x00010000 && tag != 0x74727565 && tag != 0x4F54544F) {
        return "not a TrueType/OpenType font";
    }
    const unsigned char* p = bytes.data() + start;
    const std::size_t tables = (std::size_t{p[4]} << 8) | p[5];
    if (tables == 0 || start + 12 + 16 * tables > bytes.size()) return "truncated table directory";
    for (std::size_t t = 0; t < tables; ++t) {
        const unsigned char* entry = p + 12 + 16 * t;
        const std::uint64_t offset = be32(entry + 8), length = be32(entry + 12);
        if (offset + length > bytes.size()) {
            return "truncated table '" + std::string(entry, entry + 4) + "'";
        }
    }
    return {};
}

}  // namespace

namespace {

using Glyph = Font::Impl::Glyph;

/// A glyph placed by the markup parser: pen position (text frame: x right, y down, baseline of
/// the main line at y = 0) and its pixels per font unit.
struct Placed {
    int slot;
    glm::vec2 pen;
    float unit_px;
    char32_t codepoint = 0;  ///< the character it stands for (the dot accent: U+02D9)
};

/// Recursive-descent layout of the markup into placed glyphs (see font.h for the syntax).
class Layouter {
  public:
    Layouter(const Font::Impl& font, std::string_view markup)
        : font_(font), text_(decode_utf8(markup)) {}

    /// Lays out the whole text at em size `em`; returns the pen advance.
    float run(float em) {
        while (at_ < text_.size()) atom(em, 0, /*in_group=*/false);
        return x_;
    }
    const std::vector<Placed>& placed() const { return placed_; }

  private:
    void sequence(float em, float baseline) {
        const Nesting nesting(depth_);
        while (at_ < text_.size()) {
            if (text_[at_] == U'}') {
                ++at_;
                return;
            }
            atom(em, baseline, /*in_group=*/true);
        }
    }

    void argument(float em, float baseline) {
        if (at_ >= text_.size()) return;
        if (text_[at_] == U'{') {
            ++at_;
            sequence(em, baseline);
        } else {
            atom(em, baseline, /*in_group=*/true);
        }
    }

    void atom(float em, float baseline, bool in_group) {
        const char32_t c = text_[at_++];
        if (c == U'\\') {
            command(em, baseline);
        } else if ((c == U'_' || c == U'^') && depth_ < kMaxDepth) {
            if (at_ >= text_.size()) {
                emit(c, em, baseline);
                return;
            }
            const float shift = c == U'_' ? kSubShift * em : -kSupShift * em;
            prev_ = -1;
            const Nesting nesting(depth_);
            argument(em * kScriptScale, baseline + shift);
            prev_ = -1;
        } else if (c == U'{' && depth_ < kMaxDepth) {
            sequence(em, baseline);
        } else if (c == U'}' && in_group) {
            --at_;  // closes the enclosing group; sequence() consumes it
        } else {
            emit(c, em, baseline);
        }
    }

    void command(float em, float baseline) {
        if (at_ >= text_.size()) {
            emit(U'\\', em, baseline);
            return;
        }
        const char32_t d = text_[at_];
        if (d == U'\\' || d == U'_' || d == U'^' || d == U'{' || d == U'}' || d == U' ') {
            ++at_;
            emit(d, em, baseline);
            return;
        }
        std::string name;
        while (at_ < text_.size() && text_[at_] < 128 &&
               std::isalpha(static_cast<int>(text_[at_]))) {
            name += static_cast<char>(text_[at_++]);
        }
        if (!name.empty() && at_ < text_.size() && text_[at_] == U' ') ++at_;  // as TeX does
        if (name == "dot" && depth_ < kMaxDepth) {
            dot(em, baseline);
            return;
        }
        const auto symbols = Font::symbol_names();
        const auto it = std::find_if(symbols.begin(), symbols.end(),
                                     [&](const auto& entry) { return entry.first == name; });
        if (it != symbols.end()) {
            emit(it->second, em, baseline);
            return;
        }
        emit(U'\\', em, baseline);
        for (char ch : name) emit(static_cast<unsigned char>(ch), em, baseline);
    }

    /// \dot{...}: the argument, then a dot centred over its ink (or its advance if blank).
    void dot(float em, float baseline) {
        const std::size_t first = placed_.size();
        const float x_before = x_;
        argument(em, baseline);
        float left = x_before, right = x_, top = baseline;
        bool any = false;
        for (std::size_t p = first; p < placed_.size(); ++p) {
            const Glyph& g = font_.glyphs[placed_[p].slot];
            if (!g.ink) continue;
            const float u = placed_[p].unit_px;
            const float l = placed_[p].pen.x + g.x0 * u, r = placed_[p].pen.x + g.x1 * u;
            const float t = placed_[p].pen.y - g.y1 * u;
            left = any ? std::min(left, l) : l;
            right = any ? std::max(right, r) : r;
            top = any ? std::min(top, t) : t;
            any = true;
        }
        const Glyph& d = font_.glyphs[font_.dot];
        const float u = font_.unit_px * em;
        const glm::vec2 pen{(left + right) / 2 - (d.x0 + d.x1) / 2.0f * u,
                            top - kDotGap * em + d.y0 * u};
        placed_.push_back({font_.dot, pen, u, kDotAbove});
    }

    void emit(char32_t c, float em, float baseline) {
        if (c == U'\t' || c == U'\n' || c == U'\r') c = U' ';
        const int slot = font_.slot(c);
        const Glyph& g = font_.glyphs[slot];
        const float u = font_.unit_px * em;
        if (prev_ >= 0) {
            x_ += stbtt_GetGlyphKernAdvance(&font_.info, font_.glyphs[prev_].index, g.index) * u;
        }
        placed_.push_back({slot, {x_, baseline}, u, c});
        x_ += g.advance * u;
        prev_ = slot;
    }

    /// Counts one level of group/script nesting for its lifetime (bounds the recursion).
    struct Nesting {
        explicit Nesting(int& depth) : depth_(depth) { ++depth_; }
        ~Nesting() { --depth_; }
        int& depth_;
    };
    static constexpr int kMaxDepth = 32;  ///< deeper braces and scripts are drawn literally

    const Font::Impl& font_;
    int depth_ = 0;
    std::vector<char32_t> text_;
    std::size_t at_ = 0;
    float x_ = 0;
    int prev_ = -1;
    std::vector<Placed> placed_;
};

/// Text laid out and aligned: placed glyphs, their ink box and the map to pixel space.
struct Arranged {
    std::vector<Placed> placed;
    glm::vec2 ink_min{0}, ink_max{0};  ///< text frame
    bool any_ink = false;
    glm::vec2 offset{0};  ///< text frame -> aligned text frame
    glm::vec2 anchor{0};
    bool vertical = false;

    glm::vec2 to_pixels(glm::vec2 p) const {
        const glm::vec2 o = p + offset;
        return vertical ? anchor + glm::vec2{o.y, -o.x} : anchor + o;
    }
};

Arranged arrange(const Font::Impl& font, std::string_view markup, glm::vec2 anchor,
                 const TextStyle& style) {
    Arranged a;
    Layouter layouter(font, markup);
    const float advance = layouter.run(style.size_px);
    a.placed = layouter.placed();
    for (const Placed& p : a.placed) {
        const Glyph& g = font.glyphs[p.slot];
        if (!g.ink) continue;
        const glm::vec2 lo{p.pen.x + g.x0 * p.unit_px, p.pen.y - g.y1 * p.unit_px};
        const glm::vec2 hi{p.pen.x + g.x1 * p.unit_px, p.pen.y - g.y0 * p.unit_px};
        a.ink_min = a.any_ink ? glm::min(a.ink_min, lo) : lo;
        a.ink_max = a.any_ink ? glm::max(a.ink_max, hi) : hi;
        a.any_ink = true;
    }
    const float left = a.any_ink ? a.ink_min.x : 0, right = a.any_ink ? a.ink_max.x : advance;
    switch (style.halign) {
        case HAlign::left:
            a.offset.x = -left;
            break;
        case HAlign::center:
            a.offset.x = -(left + right) / 2;
            break;
        case HAlign::right:
            a.offset.x = -right;
            break;
    }
    const float ascent = font.ascent * font.unit_px * style.size_px;
    const float descent = -font.descent * font.unit_px * style.size_px;  // > 0, below
    switch (style.valign) {
        case VAlign::top:
            a.offset.y = ascent;
            break;
        case VAlign::middle:
            a.offset.y = (ascent - descent) / 2;
            break;
        case VAlign::baseline:
            a.offset.y = 0;
            break;
        case VAlign::bottom:
            a.offset.y = -descent;
            break;
    }
    a.anchor = anchor;
    a.vertical = style.vertical;
    return a;
}

}  // namespace

Font Font::load_default() {
    // Read (or, failing that, baked) once per process: an immutable value every Canvas and
    // figure shares. The atlas and metrics come from the blob phasespace_bake_atlas baked at
    // build time with the same Impl::build; a blob that does not match the embedded font and
    // this build's bake parameters (a stale or broken build) is ignored and the font is baked
    // here instead, with the same result, only slower (the font tests fail on such a build).
    static const std::shared_ptr<const Impl> baked = [] {
        const std::span<const unsigned char> bytes = embedded::fonts("DejaVuSans.ttf");
        if (bytes.empty()) {
            throw Error("the embedded font DejaVuSans.ttf is missing from this build");
        }
        return read_or_bake(embedded::font_atlas("DejaVuSans.atlas"), bytes,
                            "DejaVuSans.ttf (embedded)");
    }();
    return Font(baked);
}

Font Font::load(const std::filesystem::path& ttf) {
    std::string bytes;
    try {
        bytes = read_bounded(ttf, InputKind::font);
    } catch (const InputError& e) {
        throw ReadError("cannot load font '" + ttf.string() + "': " +
                        (e.error_number() == ENOENT ? std::string("no such file") : e.reason()));
    }
    auto impl = std::make_shared<Impl>();
    impl->owned.assign(bytes.begin(), bytes.end());
    if (const std::string problem = font_problem(impl->owned); !problem.empty()) {
        throw ReadError("cannot load font '" + ttf.string() + "': " + problem);
    }
    impl->build(impl->owned.data(), ttf.string());
    return Font(std::move(impl));
}

int Font::atlas_width() const { return impl_->atlas_width; }
int Font::atlas_height() const { return impl_->atlas_height; }
std::span<const std::uint8_t> Font::atlas() const { return impl_->atlas; }
float Font::sdf_edge() const { return kOnEdge / 255.0f; }
bool Font::atlas_prebuilt() const { return impl_->prebuilt; }

float Font::sdf_px_per_unit(float size_px) const {
    return 255.0f / kDistPerTexel * (size_px / kAtlasEmPx);
}

std::vector<GlyphQuad> Font::layout(std::string_view utf8_markup, glm::vec2 anchor,
                                    const TextStyle& style) const {
    const Arranged a = arrange(*impl_, utf8_markup, anchor, style);
    const float w = static_cast<float>(impl_->atlas_width);
    const float h = static_cast<float>(impl_->atlas_height);
    std::vector<GlyphQuad> quads;
    quads.reserve(a.placed.size());
    for (const Placed& p : a.placed) {
        const Glyph& g = impl_->glyphs[p.slot];
        if (g.width == 0) continue;
        const float texel = p.unit_px / (kAtlasEmPx * impl_->unit_px);  // pixels per texel
        const glm::vec2 tl = p.pen + glm::vec2{g.xoff, g.yoff} * texel;
        const glm::vec2 size = glm::vec2{g.width, g.height} * texel;
        const glm::vec2 uv0{g.atlas_x / w, g.atlas_y / h};
        const glm::vec2 uv1{(g.atlas_x + g.width) / w, (g.atlas_y + g.height) / h};
        GlyphQuad q;
        q.pos[0] = a.to_pixels(tl);
        q.pos[1] = a.to_pixels(tl + glm::vec2{size.x, 0});
        q.pos[2] = a.to_pixels(tl + size);
        q.pos[3] = a.to_pixels(tl + glm::vec2{0, size.y});
        q.uv[0] = uv0;
        q.uv[1] = {uv1.x, uv0.y};
        q.uv[2] = uv1;
        q.uv[3] = {uv0.x, uv1.y};
        q.size_px = p.unit_px / impl_->unit_px;
        quads.push_back(q);
    }
    return quads;
}

std::vector<PlacedGlyph> Font::glyphs(std::string_view utf8_markup, glm::vec2 anchor,
                                      const TextStyle& style) const {
    const Arranged a = arrange(*impl_, utf8_markup, anchor, style);
    std::vector<PlacedGlyph> out;
    out.reserve(a.placed.size());
    for (const Placed& p : a.placed) {
        const Glyph& g = impl_->glyphs[p.slot];
        if (!g.ink) continue;
        out.push_back({g.index, p.codepoint, a.to_pixels(p.pen), p.unit_px / impl_->unit_px});
    }
    return out;
}

std::span<const unsigned char> Font::file_bytes() const {
    if (!impl_->owned.empty()) return impl_->owned;
    return embedded::fonts("DejaVuSans.ttf");
}

TextBox Font::measure(std::string_view utf8_markup, glm::vec2 anchor,
                      const TextStyle& style) const {
    const Arranged a = arrange(*impl_, utf8_markup, anchor, style);
    if (!a.any_ink) return {anchor, anchor};
    const glm::vec2 p = a.to_pixels(a.ink_min), q = a.to_pixels(a.ink_max);
    return {glm::min(p, q), glm::max(p, q)};
}

float Font::advance(std::string_view utf8_markup, float size_px) const {
    return Layouter(*impl_, utf8_markup).run(size_px);
}

float Font::ascent(float size_px) const { return impl_->ascent * impl_->unit_px * size_px; }
float Font::descent(float size_px) const { return impl_->descent * impl_->unit_px * size_px; }
bool Font::has_glyph(char32_t codepoint) const { return impl_->slot_of.contains(codepoint); }

std::array<int, 4> Font::atlas_rect(char32_t codepoint) const {
    const Glyph& g = impl_->glyphs[impl_->slot(codepoint)];
    return {g.atlas_x, g.atlas_y, g.width, g.height};
}

std::span<const std::pair<std::string_view, char32_t>> Font::symbol_names() { return kSymbols; }

}  // namespace phasespace::text

#pragma once
// The text layer: fonts (TrueType through stb_truetype), their signed-distance-field atlas
// (baked at run time or at build time by bake_atlas.cpp, font_bake.cpp) and the layout of a
// small math markup. It may use core (errors, the thread pool, UTF-8) and io (the atlas
// generator's atomic output file), nothing above: it knows no GL, which the render layer adds.
//
// Text on the CPU side: a font's glyphs baked into a signed-distance-field atlas, and layout of
// a small math markup into textured quads (pixel coordinates, y down). No GL here: the GL layer
// uploads atlas() as an R8 texture and draws the quads.
//
// Markup (one line of UTF-8):
//   _x  ^x            subscript / superscript of one character (or one \command); 0.7x the size,
//                     baseline 0.2 em lower / 0.38 em higher; scripts nest and follow each other
//                     (x_1^2 puts the 2 after the 1, not above it)
//   _{...}  ^{...}    subscript / superscript of a group
//   \dot{q}  \dot q   a dot accent (U+02D9) centred over the ink of q (or of a group), 0.08 em
//                     above it; it adds no advance
//   \\ \_ \^ \{ \}    the literal characters ("\ " is a space); { ... } alone only groups
//   \name             a Greek letter or symbol, TeX names; as in TeX one space after a name is
//                     swallowed ("\Delta t" is Δt, "\Delta\ t" is Δ t):
//   \Delta Δ \Gamma Γ \Lambda Λ \Omega Ω \Phi Φ \Pi Π \Psi Ψ \Sigma Σ \Theta Θ \Upsilon Υ \Xi Ξ
//   \alpha α \approx ≈ \beta β \cdot ⋅ \chi χ \deg ° \delta δ \ell ℓ \epsilon ϵ \equiv ≡ \eta η
//   \gamma γ \ge ≥ \geq ≥ \hbar ℏ \in ∈ \infty ∞ \int ∫ \iota ι \kappa κ \lambda λ \langle ⟨
//   \ldots … \le ≤ \leftarrow ← \leq ≤ \mapsto ↦ \minus − \mp ∓ \mu μ \nabla ∇ \neq ≠ \nu ν
//   \omega ω \omicron ο \partial ∂ \phi ϕ \pi π \pm ± \prime ′ \prod ∏ \propto ∝ \psi ψ \rangle ⟩
//   \rho ρ \rightarrow → \sigma σ \sim ∼ \sqrt √ \sum ∑ \tau τ \theta θ \times × \to → \upsilon υ
//   \varepsilon ε \varphi φ \varrho ϱ \vartheta ϑ \xi ξ \zeta ζ
// Anything else is literal text; an unknown \name is shown as typed. Nesting deeper than 32
// levels is shown literally.
//
// Glyph set baked into the atlas (fixed, in this order, so the atlas bytes are identical on
// every run): printable ASCII, Latin-1 U+00A0-U+00FF, Greek capitals and small letters
// (Α..Ω, α..ω, with ς ϑ ϕ ϵ ϱ ϖ), the named symbols above and a few more (− ⋅ ∙ ′ ″ ˙ U+0307 …
// – — ‘ ’ “ ” ‖ † • € ∮ ⇒ ∀ ∃ U+FFFD). Invalid UTF-8 becomes U+FFFD; a character outside the
// set is drawn as U+FFFD (or '?' if the font lacks it, or .notdef). Tabs and line breaks are
// drawn as spaces (one line only).

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/vec2.hpp>

namespace phasespace::text {

/// Horizontal anchoring of the ink box: its left edge, centre or right edge on the anchor (text
/// with no ink uses its advance instead).
enum class HAlign { left, center, right };
/// top = ascender line, bottom = descender line, middle = halfway between them ((ascent +
/// descent) / 2, close to half the cap height), baseline = the baseline.
enum class VAlign { top, middle, baseline, bottom };

struct TextStyle {
    float size_px = 16;  ///< em size in output pixels (as CSS font-size)
    HAlign halign = HAlign::left;
    VAlign valign = VAlign::baseline;
    bool vertical = false;  ///< rotated 90 deg counter-clockwise, reads bottom to top
};

/// One glyph: pixel coords (y down) of its 4 corners in order top-left, top-right,
/// bottom-right, bottom-left of the glyph as read, and the matching atlas uv in [0,1]
/// (v = 0 is the atlas' first row).
struct GlyphQuad {
    glm::vec2 pos[4];
    glm::vec2 uv[4];
    /// Em size this glyph is drawn at: TextStyle::size_px, smaller in sub/superscripts. Use
    /// sdf_px_per_unit(size_px) of the quad for an exactly one-pixel antialiasing ramp.
    float size_px = 0;
};

/// One glyph for an outline renderer (PDF, SVG): the font's glyph index, the character it
/// stands for, its pen (baseline origin, pixels; for vertical text the baseline runs up from
/// it) and its em size in pixels.
struct PlacedGlyph {
    int index = 0;
    char32_t codepoint = 0;
    glm::vec2 pen{0};
    float size_px = 0;
};

/// Pixel-space bounding box of the ink (min = top-left, max = bottom-right).
struct TextBox {
    glm::vec2 min, max;
    float width() const { return max.x - min.x; }
    float height() const { return max.y - min.y; }
};

/// A TrueType font baked into an SDF atlas. Cheap to copy (shares its immutable data); all
/// const members are safe to call from several threads.
class Font {
  public:
    /// The embedded DejaVu Sans.
    static Font load_default();
    /// A TrueType/OpenType file; throws ReadError naming the file (missing, not a font).
    static Font load(const std::filesystem::path& ttf);

    int atlas_width() const;
    int atlas_height() const;
    /// R8 signed-distance-field atlas, atlas_width() * atlas_height() bytes, top row first;
    /// values above sdf_edge() are inside a glyph.
    std::span<const std::uint8_t> atlas() const;
    /// Whether the atlas and metrics were baked at build time (the embedded DejaVu Sans, from the
    /// blob compiled into the binary) rather than when the font was loaded.
    bool atlas_prebuilt() const;
    /// Atlas value (0..1) on the glyph outline: 128/255 (about 0.5).
    float sdf_edge() const;
    /// Output pixels spanned by one unit (0..1) of atlas value at this text size:
    /// alpha = clamp(0.5 + (d - sdf_edge()) * sdf_px_per_unit(size_px), 0, 1) is AA coverage.
    float sdf_px_per_unit(float size_px) const;

    /// Quads of `utf8_markup` drawn at `anchor` (pixels) with `style`; whitespace gives no quad.
    std::vector<GlyphQuad> layout(std::string_view utf8_markup, glm::vec2 anchor,
                                  const TextStyle& style) const;
    /// The glyphs with ink that layout() draws quads for, placed at the same pens and sizes, for
    /// drawing the font's outlines instead of the atlas.
    std::vector<PlacedGlyph> glyphs(std::string_view utf8_markup, glm::vec2 anchor,
                                    const TextStyle& style) const;
    /// The font file (TrueType bytes), for a renderer that embeds the font.
    std::span<const unsigned char> file_bytes() const;
    /// The ink bounding box of what layout() draws (glyph outlines, without SDF padding);
    /// {anchor, anchor} when nothing is drawn.
    TextBox measure(std::string_view utf8_markup, glm::vec2 anchor, const TextStyle& style) const;
    /// Horizontal advance of the laid-out markup in pixels (pen travel, includes spaces).
    float advance(std::string_view utf8_markup, float size_px) const;

    /// Ascender and descender (negative, below the baseline) in pixels at `size_px`.
    float ascent(float size_px) const;
    float descent(float size_px) const;
    /// Whether `codepoint` has its own glyph in the atlas (else it is drawn as U+FFFD or '?').
    bool has_glyph(char32_t codepoint) const;
    /// Atlas rectangle {x, y, width, height} in texels of the glyph drawn for `codepoint`
    /// (width 0 for blank glyphs such as the space).
    std::array<int, 4> atlas_rect(char32_t codepoint) const;

    /// The \names the markup knows, with their code points (sorted by name).
    static std::span<const std::pair<std::string_view, char32_t>> symbol_names();

    struct Impl;

  private:
    explicit Font(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
    std::shared_ptr<const Impl> impl_;
};

}  // namespace phasespace::text

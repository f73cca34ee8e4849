#pragma once
// Internal to the text layer (src/text/font*.cpp, the atlas generator and the font tests):
// Font's data, the SDF atlas bake, and the atlas blob that carries a bake from build time to
// run time.
//
// The embedded DejaVu Sans is baked once at build time by phasespace_bake_atlas (bake_atlas.cpp,
// the same Impl::build as a run-time bake) into a blob that is compiled into the binary;
// Font::load_default() reads that blob instead of baking, when its header matches the embedded
// font and this build's bake parameters (else it bakes at run time, with the same result).
//
// Blob layout (version 1; every integer little-endian, floats as their IEEE-754 bits):
//   header   "PSATLAS\0", u32 version, u32 header bytes (72),
//            u64 font size, u32 font CRC-32, u32 glyph-set CRC-32 (of the code points, u32 LE),
//            f32 em px, u32 padding, u32 on-edge value, f32 distance per texel,
//            u32 atlas width, u32 gap, u32 payload bytes, u32 payload CRC-32,
//            u64 reserved (0)
//   payload  f32 unit_px, i32 ascent, i32 descent, i32 fallback slot, i32 dot slot,
//            i32 atlas width, i32 atlas height, u32 glyph count, u32 code point count,
//            per glyph 13 x i32 (index, atlas x, atlas y, width, height, xoff, yoff, advance,
//            x0, y0, x1, y1, ink 0/1),
//            per code point (ascending) u32 code point, i32 slot,
//            the atlas, width x height bytes, top row first.

#include <stb_truetype.h>

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "text/font.h"

namespace phasespace::text {
namespace detail {

// Bake parameters (in the blob header: a blob baked with other values is not used).
constexpr float kAtlasEmPx = 48;  ///< em size (pixels) the distance fields are rendered at
constexpr int kPadding = 7;       ///< texels of distance field around each glyph's bitmap box
constexpr unsigned char kOnEdge = 128;
/// Atlas value change per texel of distance: 0 is reached exactly at the padding's outer edge.
constexpr float kDistPerTexel = 128.0f / kPadding;
constexpr int kAtlasWidth = 1024;
constexpr int kGap = 1;  ///< empty (far outside) texels between packed glyphs

constexpr char32_t kReplacement = 0xFFFD;
constexpr char32_t kDotAbove = 0x02D9;

/// Version of the blob layout above; bump it with any change to the layout or to the baking.
constexpr std::uint32_t kAtlasBlobVersion = 1;

/// The glyphs baked into every atlas, in baking order (see font.h).
std::vector<char32_t> glyph_set();

}  // namespace detail

struct Font::Impl {
    struct Glyph {
        int index = 0;                       ///< glyph index in the font
        int atlas_x = 0, atlas_y = 0;        ///< top-left texel in the atlas
        int width = 0, height = 0;           ///< texels (0 for blank glyphs)
        int xoff = 0, yoff = 0;              ///< bitmap top-left from the pen, atlas texels, y down
        int advance = 0;                     ///< font units
        int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< ink box, font units, y up
        bool ink = false;
        bool operator==(const Glyph&) const = default;
    };

    std::vector<unsigned char> owned;  ///< the font file for load(); empty for the embedded font
    stbtt_fontinfo info{};
    float unit_px = 0;  ///< pixels per font unit at a 1 px em
    int ascent = 0, descent = 0;
    std::vector<Glyph> glyphs;
    std::unordered_map<char32_t, int> slot_of;  ///< code point -> glyphs[] index
    int fallback = 0;                           ///< slot drawn for code points not in the set
    int dot = 0;                                ///< slot of the dot accent
    int atlas_width = detail::kAtlasWidth, atlas_height = 0;
    /// The atlas: atlas_owned's bytes (a run-time bake) or the embedded blob's (a build-time one).
    std::span<const std::uint8_t> atlas;
    std::vector<std::uint8_t> atlas_owned;
    bool prebuilt = false;  ///< the atlas and metrics came from a build-time blob

    /// Bakes the atlas of the font at `data` (the whole font file, kept alive by the caller);
    /// throws phasespace::Error naming `name` if stb_truetype cannot read it.
    void build(const unsigned char* data, const std::string& name);
    int slot(char32_t cp) const {
        const auto it = slot_of.find(cp);
        return it == slot_of.end() ? fallback : it->second;
    }
};

namespace detail {

/// The blob of a baked font (see the layout above); `font` is the font file that was baked.
std::vector<std::uint8_t> write_atlas_blob(const Font::Impl& baked,
                                           std::span<const unsigned char> font);

/// Fills `impl` from `blob` for the font file `font` (kept alive by the caller, as the blob,
/// whose atlas bytes `impl` points at). Returns "" on success, else why the blob was refused
/// (bad magic or version, another font, other bake parameters or glyph set, a size, checksum,
/// slot or rectangle that does not add up); `impl` is then unusable.
std::string read_atlas_blob(Font::Impl& impl, std::span<const std::uint8_t> blob,
                            std::span<const unsigned char> font);

/// The font `font` (kept alive by the caller, as the blob) from `blob` if read_atlas_blob
/// accepts it, else baked now (Impl::build; throws naming `name` if the font is unusable).
std::shared_ptr<const Font::Impl> read_or_bake(std::span<const std::uint8_t> blob,
                                               std::span<const unsigned char> font,
                                               const std::string& name);

}  // namespace detail
}  // namespace phasespace::text

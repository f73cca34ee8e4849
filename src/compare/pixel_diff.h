#pragma once
// Per-pixel classification compatible with pixelmatch 7.x: the YIQ colour distance of
// Kotsarenko & Ramos and the anti-aliasing detector of Vysniauskas, computed with the same
// double-precision operations in the same order, so the counts equal pixelmatch's.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/names.h"
#include "io/image.h"

namespace phasespace::compare {

/// What one pixel position is after comparing the two images.
enum class PixelClass : std::uint8_t {
    same,              ///< identical RGBA bytes
    similar,           ///< YIQ distance at or below the threshold
    antialiased,       ///< above the threshold but detected as anti-aliasing (not counted)
    different,         ///< above the threshold; the actual pixel is not darker
    different_darker,  ///< above the threshold; the actual pixel is darker (pixelmatch's alt
                       ///< colour)
    ignored,           ///< masked out by --ignore or --mask; never compared
};

inline bool is_different(PixelClass c) {
    return c == PixelClass::different || c == PixelClass::different_darker;
}

/// What semi-transparent pixels are blended against before their colours are compared.
enum class AlphaBackground {
    checkerboard,  ///< pixelmatch 7.x default (`checkerboard: true`): a position-dependent pattern
    white,         ///< pixelmatch's `checkerboard: false`
};
inline constexpr auto kAlphaBackgroundNames = name_table<AlphaBackground>({
    {AlphaBackground::checkerboard, "checkerboard"},
    {AlphaBackground::white, "white"},
});

struct PixelDiffParams {
    double threshold = 0.1;   ///< 0..1; squared YIQ distances above 35215 * threshold^2 differ
    bool include_aa = false;  ///< count anti-aliased pixels as different (pixelmatch includeAA)
    AlphaBackground background = AlphaBackground::checkerboard;
};

/// pixelmatch's signed squared YIQ distance between pixel `p1` of one image and `p2` of the other
/// (4 bytes RGBA each); negative when `p2` is darker. `offset` is the pixels' byte offset in
/// the image (it selects the checkerboard colour). 0 for identical pixels.
double yiq_delta(const std::uint8_t* p1, const std::uint8_t* p2, std::size_t offset,
                 AlphaBackground background);

/// Whether pixel (x, y) of `img` looks like anti-aliasing, as pixelmatch's `antialiased(img,
/// x, y, ..., a32 = img, b32 = other)`: `img` and `other` are width x height RGBA8 byte arrays.
bool is_antialiased(std::span<const std::uint8_t> img, std::span<const std::uint8_t> other, int x,
                    int y, int width, int height, AlphaBackground background);

/// Classifies every pixel of two same-sized images, row after row from the top.
/// @param[in] ignore  empty, or width * height flags; non-zero positions become `ignored`
/// @param[in] threads  worker threads over row bands (0: the hardware's); the same classes
///                     for every count
std::vector<PixelClass> classify_pixels(const io::Image& expected, const io::Image& actual,
                                        std::span<const std::uint8_t> ignore,
                                        const PixelDiffParams& params, int threads = 1);

}  // namespace phasespace::compare

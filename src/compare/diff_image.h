#pragma once
// Diff images of a comparison: pixelmatch's overlay, an amplified heat map, or both inputs and
// the overlay side by side. Ignored pixels are hatched in the diff.

#include <optional>
#include <span>
#include <string_view>

#include "compare/pixel_diff.h"
#include "core/names.h"
#include "io/image.h"

namespace phasespace::compare {

enum class DiffMode {
    overlay,  ///< pixelmatch's output image: differing red, anti-aliased yellow, rest faded grey
    heat,  ///< the largest channel |difference| x heat_gain through a black-red-yellow-white ramp
    side,  ///< expected | actual | overlay, side by side
};

/// The command-line names of the diff modes.
inline constexpr auto kDiffModeNames = name_table<DiffMode>({
    {DiffMode::overlay, "overlay"},
    {DiffMode::heat, "heat"},
    {DiffMode::side, "side"},
});

struct Rgb8 {
    std::uint8_t r = 0, g = 0, b = 0;
};

struct DiffImageParams {
    DiffMode mode = DiffMode::overlay;
    double alpha = 0.1;                  ///< pixelmatch `alpha`: opacity of unchanged pixels
    Rgb8 aa_color{255, 255, 0};          ///< pixelmatch `aaColor`
    Rgb8 diff_color{255, 0, 0};          ///< pixelmatch `diffColor`
    std::optional<Rgb8> diff_color_alt;  ///< pixelmatch `diffColorAlt`: actual darker
    int heat_gain = 4;                   ///< heat: |difference| multiplier before the ramp
};

/// The diff image of two same-sized images given their per-pixel classes (classify_pixels).
io::Image make_diff_image(const io::Image& expected, const io::Image& actual,
                          std::span<const PixelClass> classes, const DiffImageParams& params);

/// The hatch colour of ignored pixel (x, y): 4-px diagonal stripes of two greys.
Rgb8 hatch_at(int x, int y);

}  // namespace phasespace::compare

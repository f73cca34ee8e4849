#pragma once
// CIEDE2000 colour difference (Sharma, Wu, Dalal 2005) of sRGB pixels, as looks-same measures
// it: each pixel composited over white, sRGB (D65) -> CIE L*a*b*, then Delta E 2000.

#include <cstdint>
#include <span>

#include "io/image.h"

namespace phasespace::compare {

struct Lab {
    double l = 0, a = 0, b = 0;
};

/// CIEDE2000 Delta E between two L*a*b* colours (kL = kC = kH = 1).
double ciede2000(const Lab& p, const Lab& q);

/// The L*a*b* (D65 white, Xn = 0.95047, Zn = 1.08883) of an 8-bit sRGB colour.
Lab srgb_to_lab(std::uint8_t r, std::uint8_t g, std::uint8_t b);

/// The largest Delta E over the pixels and how many exceed a bound.
struct DeltaEStats {
    double max = 0;       ///< largest CIEDE2000 over the compared pixels
    long long above = 0;  ///< pixels whose Delta E exceeds `bound`
};

/// CIEDE2000 of every pixel pair, each composited over white (pixels with equal RGBA bytes
/// and pixels with a non-zero `ignore` flag are 0). `threads`: as for the other metrics;
/// the result is the same for every count.
DeltaEStats delta_e(const io::Image& expected, const io::Image& actual, double bound,
                    std::span<const std::uint8_t> ignore = {}, int threads = 1);

}  // namespace phasespace::compare

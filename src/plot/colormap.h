#pragma once
// A perceptual colour map and the colour bar that explains it: how a figure maps a number (a
// spring's stiffness, say) to colour so that equal steps look equal and order reads as
// lightness, also in grey and for colour-blind readers.

#include <optional>
#include <string>
#include <utility>

#include "plot/theme.h"

namespace phasespace::plot {

/// The colour of `t` in [0, 1] (clamped) on our viridis-like map, computed, not tabulated: a
/// path in Oklab (Ottosson 2020) whose lightness rises linearly from L = 0.32 (dark violet) to
/// L = 0.92 (yellow) while the hue turns from 300 to 105 degrees through blue, teal and green;
/// the chroma (0.10 ... 0.17) is reduced where sRGB cannot show it. Lightness is monotone,
/// so the map reads in order without hue and with the common colour-vision deficiencies.
Color perceptual_color(double t);

/// The same path with its lightness running from `lightness_lo` (t = 0) to `lightness_hi`
/// (t = 1) instead of 0.32 ... 0.92; the hue and chroma follow t as before.
Color perceptual_color(double t, double lightness_lo, double lightness_hi);

/// The colour of `t` on `theme`'s part of the map (Theme::map_lightness_lo ... _hi): the map every
/// colour-mapped mark (colour_by, final states, densities, colour bars) is drawn in.
Color map_color(const Theme& theme, double t);

/// The Oklab lightness of an sRGB colour (for tests and contrast checks).
double oklab_lightness(Color c);

/// A colour bar beside a panel's plot rectangle: perceptual_color from `min` (bottom) to `max`
/// (top), with ticks and `label`.
struct ColorBar {
    double min = 0, max = 1;
    std::string label;  ///< markup, e.g. "stiffness k [N/m]"
    bool log = false;   ///< the map runs over log(value) (min > 0), with decade ticks
};

}  // namespace phasespace::plot

#pragma once
// The WCAG 2 contrast ratio, implemented for the tests from its definition (WCAG 2.x, "relative
// luminance" and "contrast ratio"), not from plot's code: shared by the theme and the figure
// contrast tests.

#include <algorithm>
#include <cmath>

#include "plot/theme.h"

namespace phasespace::test {

/// One 8-bit sRGB channel, as the theme's float stores it: the byte it is written as.
inline double wcag_channel(float c) {
    const double s = std::round(std::clamp(static_cast<double>(c), 0.0, 1.0) * 255.0) / 255.0;
    // WCAG 2: R_sRGB <= 0.04045 ? R_sRGB / 12.92 : ((R_sRGB + 0.055) / 1.055) ^ 2.4
    return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
}

/// WCAG 2 relative luminance: L = 0.2126 R + 0.7152 G + 0.0722 B of the linearised channels.
inline double luminance(plot::Color c) {
    return 0.2126 * wcag_channel(c.r) + 0.7152 * wcag_channel(c.g) + 0.0722 * wcag_channel(c.b);
}

/// WCAG 2 contrast ratio (L1 + 0.05) / (L2 + 0.05), L1 the lighter.
inline double contrast(plot::Color a, plot::Color b) {
    const double la = luminance(a), lb = luminance(b);
    return (std::max(la, lb) + 0.05) / (std::min(la, lb) + 0.05);
}

/// `top` (straight alpha) over the opaque `under`, as GL's blending of sRGB bytes does.
inline plot::Color over(plot::Color top, plot::Color under) {
    const float a = top.a;
    return {top.r * a + under.r * (1 - a), top.g * a + under.g * (1 - a),
            top.b * a + under.b * (1 - a), 1};
}

}  // namespace phasespace::test

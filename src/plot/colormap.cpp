#include "plot/colormap.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace phasespace::plot {
namespace {

/// sRGB transfer function (IEC 61966-2-1) from linear light.
double encode(double x) {
    return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1 / 2.4) - 0.055;
}
double decode(double x) { return x <= 0.04045 ? x / 12.92 : std::pow((x + 0.055) / 1.055, 2.4); }

/// Linear sRGB of Oklab (L, a, b), with Ottosson's published matrices.
std::array<double, 3> oklab_to_linear(double L, double a, double b) {
    const double l_ = L + 0.3963377774 * a + 0.2158037573 * b;
    const double m_ = L - 0.1055613458 * a - 0.0638541728 * b;
    const double s_ = L - 0.0894841775 * a - 1.2914855480 * b;
    const double l = l_ * l_ * l_, m = m_ * m_ * m_, s = s_ * s_ * s_;
    return {4.0767416621 * l - 3.3077115913 * m + 0.2309699292 * s,
            -1.2684380046 * l + 2.6097574011 * m - 0.3413193965 * s,
            -0.0041960863 * l - 0.7034186147 * m + 1.7076147010 * s};
}

bool in_gamut(const std::array<double, 3>& rgb) {
    return std::all_of(rgb.begin(), rgb.end(),
                       [](double x) { return x >= -1e-9 && x <= 1 + 1e-9; });
}

/// The map's colour at Oklab lightness L and path position t in [0, 1]: the hue turns from 300
/// to 105 degrees, the chroma grows from 0.10 to 0.17 and is reduced where sRGB cannot show it.
Color color_at(double L, double t) {
    const double hue = (300.0 - 195.0 * t) * std::numbers::pi / 180;
    double chroma = 0.10 + 0.07 * t;
    std::array<double, 3> rgb = oklab_to_linear(L, chroma * std::cos(hue), chroma * std::sin(hue));
    // the largest chroma up to the path's that sRGB shows, by bisection
    if (!in_gamut(rgb)) {
        double lo = 0, hi = chroma;
        for (int i = 0; i < 40; ++i) {
            const double c = 0.5 * (lo + hi);
            (in_gamut(oklab_to_linear(L, c * std::cos(hue), c * std::sin(hue))) ? lo : hi) = c;
        }
        chroma = lo;
        rgb = oklab_to_linear(L, chroma * std::cos(hue), chroma * std::sin(hue));
    }
    const auto ch = [](double x) { return static_cast<float>(encode(std::clamp(x, 0.0, 1.0))); };
    return {ch(rgb[0]), ch(rgb[1]), ch(rgb[2]), 1.0f};
}

}  // namespace

Color perceptual_color(double t) {
    t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
    return color_at(0.32 + 0.60 * t, t);
}

Color perceptual_color(double t, double lightness_lo, double lightness_hi) {
    t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
    return color_at(lightness_lo + (lightness_hi - lightness_lo) * t, t);
}

Color map_color(const Theme& theme, double t) {
    return perceptual_color(t, theme.map_lightness_lo, theme.map_lightness_hi);
}

double oklab_lightness(Color c) {
    const double r = decode(c.r), g = decode(c.g), b = decode(c.b);
    const double l = 0.4122214708 * r + 0.5363325363 * g + 0.0514459929 * b;
    const double m = 0.2119034982 * r + 0.6806995451 * g + 0.1073969566 * b;
    const double s = 0.0883024619 * r + 0.2817188376 * g + 0.6299787005 * b;
    return 0.2104542553 * std::cbrt(l) + 0.7936177850 * std::cbrt(m) - 0.0040720468 * std::cbrt(s);
}

}  // namespace phasespace::plot

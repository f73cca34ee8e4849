#include "plot/theme.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <string>

#include "core/error.h"
#include "plot/colormap.h"

namespace phasespace::plot {
namespace {

Color hex(unsigned rgb) {
    return {static_cast<float>((rgb >> 16) & 0xff) / 255.0f,
            static_cast<float>((rgb >> 8) & 0xff) / 255.0f, static_cast<float>(rgb & 0xff) / 255.0f,
            1.0f};
}

}  // namespace

namespace {

/// Okabe-Ito, then Tol, each darkened towards black (hue kept) to a WCAG 2 contrast of 4.5 on
/// white: vermillion, orange, bluish green, blue, reddish purple, sky blue, indigo, wine, teal,
/// olive, green, purple, steel blue.
constexpr unsigned kLightPalette[13] = {0xC05500, 0x9C6C00, 0x008561, 0x0072B2, 0xA26085,
                                        0x3B7BA0, 0x332288, 0x882255, 0x348174, 0x787828,
                                        0x117733, 0xAA4499, 0x5078A1};
/// The same hues lightened towards white to a contrast of 4.5 on the dark theme's panel and on
/// a #303030 slide.
constexpr unsigned kDarkPalette[13] = {0xDE8238, 0xE69F00, 0x24AC87, 0x54A1CB, 0xCF80AB,
                                       0x56B4E9, 0x9B93C5, 0xE07A9E, 0x44AA99, 0x9D9D3B,
                                       0x64A77A, 0xC683BB, 0x6B9DCE};

std::array<Color, 13> palette(const unsigned (&rgb)[13]) {
    std::array<Color, 13> out{};
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = hex(rgb[i]);
    return out;
}

/// Light text and colours, for a dark background.
void make_dark(Theme& t) {
    t.frame = {0.85f, 0.85f, 0.85f, 1};
    t.grid = {1, 1, 1, 0.12f};
    t.text = {0.95f, 0.95f, 0.95f, 1};
    t.muted = {0.7f, 0.7f, 0.72f, 1};
    t.legend_fill = {0.1f, 0.11f, 0.14f, 0.85f};
    t.palette = palette(kDarkPalette);
    t.unslotted = hex(0xA0A0A0);
}

/// WCAG 2 relative luminance of an sRGB colour, each channel as the 8-bit value it is written as.
double luminance(Color c) {
    const auto lin = [](float x) {
        const double v = std::round(std::clamp(static_cast<double>(x), 0.0, 1.0) * 255.0) / 255.0;
        return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
    };
    return 0.2126 * lin(c.r) + 0.7152 * lin(c.g) + 0.0722 * lin(c.b);
}

/// `top` (straight alpha) over the opaque `under`.
Color over(Color top, Color under) {
    const float a = top.a;
    return {top.r * a + under.r * (1 - a), top.g * a + under.g * (1 - a),
            top.b * a + under.b * (1 - a), 1};
}

/// What the theme's marks are seen on: the background over the slide, the panel over that, and
/// a legend box over the panel.
std::array<Color, 3> grounds(const Theme& t) {
    const Color bg = over(t.background, t.slide);
    const Color panel = over(t.panel, bg);
    return {bg, panel, over(t.legend_fill, panel)};
}

/// The lowest WCAG 2 contrast of `c` against the grounds.
double least_contrast(Color c, const std::array<Color, 3>& on) {
    double least = 1e9;
    const double l = luminance(c);
    for (const Color& g : on) {
        const double lg = luminance(g);
        least = std::min(least, (std::max(l, lg) + 0.05) / (std::min(l, lg) + 0.05));
    }
    return least;
}

/// Every colour of the map between lightness lo and hi, sampled at 129 points, has `need`.
bool map_reads(double lo, double hi, const std::array<Color, 3>& on, double need) {
    for (int i = 0; i <= 128; ++i)
        if (least_contrast(perceptual_color(i / 128.0, lo, hi), on) < need) return false;
    return true;
}

/// Sets the theme's map lightness (the widest part of 0.32 ... 0.92 that reads: the top end
/// lowered on a light ground, the bottom end raised on a dark one, by bisection to a contrast
/// of 3.1, a margin over WCAG's 3 for the levels between the samples) and its faint colour
/// (muted towards the panel, to a contrast of 3.2).
void make_readable(Theme& t) {
    const std::array<Color, 3> on = grounds(t);
    constexpr double kNeed = 3.1;
    double lo = 0.32, hi = 0.92;
    if (!map_reads(lo, hi, on, kNeed)) {
        // a light ground loses the top of the lightness range, a dark one the bottom
        const bool light_ground = luminance(on[1]) > 0.18;
        const auto reads = [&](double end) {
            return light_ground ? map_reads(lo, end, on, kNeed) : map_reads(end, hi, on, kNeed);
        };
        double good = light_ground ? lo + 0.1 : hi - 0.1, bad = light_ground ? hi : lo;
        for (int i = 0; i < 24; ++i) {
            const double m = 0.5 * (good + bad);
            (reads(m) ? good : bad) = m;
        }
        (light_ground ? hi : lo) = good;
    }
    t.map_lightness_lo = lo;
    t.map_lightness_hi = hi;
    // faint: the lightest (light ground) or darkest (dark ground) mix of muted and the panel
    const auto toward_panel = [&](double f) {
        const auto mix = [f](float m, float p) { return static_cast<float>(m + (p - m) * f); };
        return Color{mix(t.muted.r, on[1].r), mix(t.muted.g, on[1].g), mix(t.muted.b, on[1].b), 1};
    };
    double f0 = 0, f1 = 1;  // reads, does not
    for (int i = 0; i < 24; ++i) {
        const double f = 0.5 * (f0 + f1);
        (least_contrast(toward_panel(f), on) >= 3.2 ? f0 : f1) = f;
    }
    t.faint = toward_panel(f0);
}

/// The theme `name` before its map range and faint colour are computed.
Theme base_theme(std::string_view name) {
    Theme t;
    t.palette = palette(kLightPalette);
    t.unslotted = hex(0x767676);  // the darkest grey of contrast 4.5 on white
    if (name == "light") return t;
    if (name == "dark") {
        make_dark(t);
        t.background = {0.07f, 0.08f, 0.1f, 1};
        t.panel = {0.1f, 0.11f, 0.14f, 1};
        t.slide = t.background;
        return t;
    }
    if (name == "transparent-light" || name == "transparent") {
        // dark text and colours on no background, for a white slide
        t.background = t.panel = {0, 0, 0, 0};
        return t;
    }
    if (name == "transparent-dark") {
        make_dark(t);
        t.background = t.panel = {0, 0, 0, 0};
        t.slide = hex(0x303030);
        return t;
    }
    throw InvalidInput("unknown theme '" + std::string(name) +
                       "' (expected light, dark, transparent-light, transparent-dark or "
                       "transparent, an alias of transparent-light)");
}

/// Theme kThemes[I], made readable on its first use only (a few thousand colour-map samples:
/// a process that draws one theme pays for that one).
template <std::size_t I>
const Theme& readable_theme() {
    static const Theme t = [] {
        Theme out = base_theme(kThemes[I]);
        make_readable(out);
        return out;
    }();
    return t;
}

}  // namespace

Theme make_theme(std::string_view name) {
    static_assert(kThemes.size() == 4);
    constexpr const Theme& (*kMade[])() = {readable_theme<0>, readable_theme<1>, readable_theme<2>,
                                           readable_theme<3>};
    const std::string_view key = name == "transparent" ? "transparent-light" : name;
    for (std::size_t i = 0; i < kThemes.size(); ++i)
        if (kThemes[i] == key) return kMade[i]();
    return base_theme(name);  // throws InvalidInput for an unknown name
}

Color palette_color(int slot) {
    static const Theme light = make_theme("light");
    return palette_color(light, slot);
}

Color palette_color(const Theme& theme, int slot) {
    if (slot < 0 || static_cast<std::size_t>(slot) >= theme.palette.size()) return theme.unslotted;
    return theme.palette[static_cast<std::size_t>(slot)];
}

}  // namespace phasespace::plot

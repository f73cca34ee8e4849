#include "plot/theme.h"

#include <cstddef>
#include <iterator>
#include <string>

#include "core/error.h"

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

}  // namespace

Theme make_theme(std::string_view name) {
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

Color palette_color(int slot) {
    static const Theme light = make_theme("light");
    return palette_color(light, slot);
}

Color palette_color(const Theme& theme, int slot) {
    if (slot < 0 || static_cast<std::size_t>(slot) >= theme.palette.size()) return theme.unslotted;
    return theme.palette[static_cast<std::size_t>(slot)];
}

}  // namespace phasespace::plot

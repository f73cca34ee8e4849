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

Theme make_theme(std::string_view name) {
    Theme t;
    if (name == "light") return t;
    if (name == "dark" || name == "transparent") {
        t.background = name == "dark" ? Color{0.07f, 0.08f, 0.1f, 1} : Color{0, 0, 0, 0};
        t.panel = name == "dark" ? Color{0.1f, 0.11f, 0.14f, 1} : Color{0, 0, 0, 0};
        t.frame = {0.85f, 0.85f, 0.85f, 1};
        t.grid = {1, 1, 1, 0.12f};
        t.text = {0.95f, 0.95f, 0.95f, 1};
        t.muted = {0.7f, 0.7f, 0.72f, 1};
        t.legend_fill = {0.1f, 0.11f, 0.14f, 0.85f};
        return t;
    }
    throw InvalidInput("unknown theme '" + std::string(name) +
                       "' (expected light, dark or transparent)");
}

Color palette_color(int slot) {
    static constexpr unsigned kPalette[] = {
        0xD55E00,  // vermillion
        0xE69F00,  // orange
        0x009E73,  // bluish green
        0x0072B2,  // blue
        0xCC79A7,  // reddish purple
        0x56B4E9,  // sky blue
        0x332288,  // indigo
        0x882255,  // wine
        0x44AA99,  // teal
        0x999933,  // olive
        0x117733,  // green
        0xAA4499,  // purple
        0x6699CC,  // steel blue
    };
    if (slot < 0 || static_cast<std::size_t>(slot) >= std::size(kPalette)) return hex(0x777777);
    return hex(kPalette[slot]);
}

}  // namespace phasespace::plot

#pragma once
// Themes and the fixed, colour-blind-safe palette that schemes are drawn in (each scheme's
// slot is a registry fact, sim::SchemeInfo::color_slot; plot knows colours, not schemes).

#include <array>
#include <string_view>

#include "render/canvas.h"

namespace phasespace::plot {

using render::Color;

/// Colours and sizes of a figure; sizes in logical px, chosen to read at 1920 px on a
/// projector.
struct Theme {
    Color background{1, 1, 1, 1};
    Color panel{1, 1, 1, 1};  ///< panel background
    Color frame{0.15f, 0.15f, 0.15f, 1};
    Color grid{0, 0, 0, 0.09f};
    Color text{0.1f, 0.1f, 0.1f, 1};
    Color muted{0.35f, 0.35f, 0.35f, 1};  ///< tick labels, subtitles, exact curves
    Color legend_fill{1, 1, 1, 0.85f};
    float title_size = 40;
    float subtitle_size = 26;
    float panel_title_size = 26;
    float label_size = 22;
    float tick_size = 19;
    float legend_size = 20;
    float annotation_size = 19;
    float line_width = 3;
    float frame_width = 1.5f;
    /// What the figure is seen on, for contrast: the background when it is opaque, else the
    /// slide colour the transparent theme is made for (white; or the lightest dark slide,
    /// #303030, a transparent-dark figure is checked against).
    Color slide{1, 1, 1, 1};
    /// The scheme palette by colour slot (palette_color), each colour of WCAG 2 contrast
    /// >= 4.5 against the background, the panel and the slide (so a line or a note in it reads).
    std::array<Color, 13> palette{};
    Color unslotted{0.463f, 0.463f, 0.463f, 1};  ///< a scheme without a slot
    /// The Oklab lightness the colour map (plot/colormap.h, map_color) runs over on this theme:
    /// the widest part of the map's 0.32 ... 0.92 whose every colour has a WCAG 2 contrast of
    /// at least 3 against the panel, the background and the slide (a light slide loses the
    /// yellow end, a dark one the violet end; the hue path stays whole).
    double map_lightness_lo = 0.32, map_lightness_hi = 0.92;
    /// Lines that carry meaning but stay behind the data (flow-field arrows, streamlines,
    /// energy levels): `muted` towards the panel, opaque, to a contrast of 3.2 on every ground.
    Color faint{0.56f, 0.56f, 0.56f, 1};
};

/// The theme names, in the order of make_theme's message: "light", "dark", "transparent-light",
/// "transparent-dark".
inline constexpr std::array<std::string_view, 4> kThemes{"light", "dark", "transparent-light",
                                                         "transparent-dark"};

/// "light" (white, for slides), "dark" (near-black background, light text and colours),
/// "transparent-light" (no background; dark text and colours for a white slide),
/// "transparent-dark" (no background; light text and colours for a dark slide), or
/// "transparent", the old name, an alias of "transparent-light"; throws InvalidInput for
/// anything else.
Theme make_theme(std::string_view name);

/// Colour `slot` of the light theme's scheme palette (Okabe-Ito, then Tol, darkened to a
/// contrast of 4.5 on white), grey for a slot outside it (-1: a scheme without a slot, such as
/// a tableau given on the command line).
Color palette_color(int slot);

/// Colour `slot` of `theme`'s palette, theme.unslotted for a slot outside it.
Color palette_color(const Theme& theme, int slot);

/// `c` with its alpha multiplied by `alpha`.
inline Color with_alpha(Color c, float alpha) { return {c.r, c.g, c.b, c.a * alpha}; }

}  // namespace phasespace::plot

#pragma once
// The names the scene file uses for each enumeration, chosen once for parsing and writing.

#include "core/names.h"
#include "scene/scene.h"

namespace phasespace::scene {

inline constexpr auto kInitialKindNames = name_table<InitialKind>({
    {InitialKind::single, "single"},
    {InitialKind::ring, "ring"},
    {InitialKind::disk, "disk"},
    {InitialKind::grid, "grid"},
    {InitialKind::line, "line"},
    {InitialKind::random, "random"},
});

inline constexpr auto kPanelKindNames = name_table<PanelKind>({
    {PanelKind::phase, "phase"},
    {PanelKind::energy, "energy"},
    {PanelKind::position, "position"},
    {PanelKind::stability, "stability"},
    {PanelKind::convergence, "convergence"},
    {PanelKind::spectral_radius, "spectral-radius"},
    {PanelKind::period_error, "period-error"},
    {PanelKind::eigenvalues, "eigenvalues"},
});

inline constexpr auto kRepeatNames = name_table<Repeat>({
    {Repeat::none, "none"},
    {Repeat::scheme, "scheme"},
    {Repeat::dt, "dt"},
    {Repeat::scheme_dt, "scheme-dt"},
});

inline constexpr auto kOverlayNames = name_table<Overlay>({
    {Overlay::exact, "exact"},
    {Overlay::modified_ellipse, "modified-ellipse"},
    {Overlay::start_end, "start-end"},
    {Overlay::arrows, "arrows"},
    {Overlay::flow_field, "flow-field"},
    {Overlay::area, "area"},
    {Overlay::divergence, "divergence"},
    {Overlay::energy_sketch, "energy-sketch"},
    {Overlay::equilibria, "equilibria"},
    {Overlay::nullclines, "nullclines"},
    {Overlay::streamlines, "streamlines"},
    {Overlay::levels, "levels"},
    {Overlay::separatrices, "separatrices"},
    {Overlay::reference, "reference"},
    {Overlay::poincare, "poincare"},
    {Overlay::final_states, "final-states"},
});

inline constexpr auto kDrawNames = name_table<Draw>({
    {Draw::automatic, "auto"},
    {Draw::lines, "lines"},
    {Draw::markers, "markers"},
    {Draw::both, "both"},
    {Draw::density, "density"},
});

/// density_scale: true = log.
inline constexpr auto kDensityScaleNames = name_table<bool>({
    {true, "log"},
    {false, "linear"},
});

/// density: true = time-integrated (every sample of the run so far), false = current states.
inline constexpr auto kDensityOfNames = name_table<bool>({
    {false, "states"},
    {true, "time"},
});

inline constexpr auto kRasterNames = name_table<Raster>({
    {Raster::automatic, "auto"},
    {Raster::always, "always"},
    {Raster::never, "never"},
});

inline constexpr auto kFormatNames = name_table<Format>({
    {Format::png, "png"},
    {Format::pdf, "pdf"},
    {Format::svg, "svg"},
});

inline constexpr auto kWindowNames = name_table<Window>({
    {Window::exact, "exact"},
    {Window::orbits, "orbits"},
});

inline constexpr auto kColorByNames = name_table<ColorBy>({
    {ColorBy::none, "none"},
    {ColorBy::m, "m"},
    {ColorBy::k, "k"},
    {ColorBy::c, "c"},
});

inline constexpr auto kThemeNames = name_table<Theme>({
    {Theme::light, "light"},
    {Theme::dark, "dark"},
    {Theme::transparent_light, "transparent-light"},
    {Theme::transparent_dark, "transparent-dark"},
    {Theme::transparent_light, "transparent"},  // the old name: an alias, written as the above
});

}  // namespace phasespace::scene

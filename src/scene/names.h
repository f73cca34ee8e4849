#pragma once
// The names the scene file uses for each enumeration, chosen once for parsing and writing.

#include <array>
#include <string>
#include <string_view>
#include <utility>

#include "scene/scene.h"

namespace phasespace::scene {

inline constexpr std::pair<InitialKind, std::string_view> kInitialKindNames[] = {
    {InitialKind::single, "single"}, {InitialKind::ring, "ring"}, {InitialKind::disk, "disk"},
    {InitialKind::grid, "grid"},     {InitialKind::line, "line"}, {InitialKind::random, "random"},
};

inline constexpr std::pair<PanelKind, std::string_view> kPanelKindNames[] = {
    {PanelKind::phase, "phase"},
    {PanelKind::energy, "energy"},
    {PanelKind::position, "position"},
    {PanelKind::stability, "stability"},
    {PanelKind::convergence, "convergence"},
};

inline constexpr std::pair<Repeat, std::string_view> kRepeatNames[] = {
    {Repeat::none, "none"},
    {Repeat::scheme, "scheme"},
    {Repeat::dt, "dt"},
    {Repeat::scheme_dt, "scheme-dt"},
};

inline constexpr std::pair<Overlay, std::string_view> kOverlayNames[] = {
    {Overlay::exact, "exact"},           {Overlay::modified_ellipse, "modified-ellipse"},
    {Overlay::start_end, "start-end"},   {Overlay::arrows, "arrows"},
    {Overlay::flow_field, "flow-field"}, {Overlay::area, "area"},
    {Overlay::divergence, "divergence"},
};

inline constexpr std::pair<Theme, std::string_view> kThemeNames[] = {
    {Theme::light, "light"},
    {Theme::dark, "dark"},
    {Theme::transparent, "transparent"},
};

/// The file's name of `value` in `table`.
template <class E, std::size_t N>
std::string_view name_of(const std::pair<E, std::string_view> (&table)[N], E value) {
    for (const auto& [e, name] : table) {
        if (e == value) return name;
    }
    return "?";
}

/// "a", "b" or "c": the names of `table` for messages.
template <class E, std::size_t N>
std::string quoted_names(const std::pair<E, std::string_view> (&table)[N]) {
    std::string out;
    for (std::size_t i = 0; i < N; ++i) {
        if (i > 0) out += i + 1 == N ? " or " : ", ";
        // appended piecewise: GCC 12 at -O3 reports a false -Wrestrict for "x" + std::string
        out += '"';
        out += table[i].second;
        out += '"';
    }
    return out;
}

}  // namespace phasespace::scene

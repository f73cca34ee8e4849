#pragma once
// How a scheme looks in a figure: its title and colour, both registry facts.

#include <string>
#include <string_view>

#include "plot/theme.h"

namespace phasespace::figure {

/// The legend title of the scheme called `name` (the name itself when the registry does not
/// know it).
std::string scheme_title(const std::string& name);

/// The colour of the scheme called `name` in the light theme: its registry colour slot in plot's
/// palette, grey without one (plot::palette_color).
plot::Color scheme_color(std::string_view name);

/// The colour of the scheme called `name` in `theme`'s palette (plot::palette_color).
plot::Color scheme_color(std::string_view name, const plot::Theme& theme);

}  // namespace phasespace::figure

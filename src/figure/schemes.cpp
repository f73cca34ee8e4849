#include "figure/schemes.h"

#include <exception>

#include "sim/registry.h"

namespace phasespace::figure {

std::string scheme_title(const std::string& name) {
    try {
        return sim::find_scheme(name)->info().title;
    } catch (const std::exception&) {
        return name;
    }
}

namespace {

/// The registry colour slot of the scheme called `name`, -1 without one.
int color_slot(std::string_view name) {
    try {
        return sim::find_scheme(name)->info().color_slot;
    } catch (const std::exception&) {
        // a name the registry does not know (a malformed tableau) is drawn without a slot
    }
    return -1;
}

}  // namespace

plot::Color scheme_color(std::string_view name) { return plot::palette_color(color_slot(name)); }

plot::Color scheme_color(std::string_view name, const plot::Theme& theme) {
    return plot::palette_color(theme, color_slot(name));
}

}  // namespace phasespace::figure

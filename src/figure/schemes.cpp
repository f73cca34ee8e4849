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

plot::Color scheme_color(std::string_view name) {
    int slot = -1;
    try {
        slot = sim::find_scheme(name)->info().color_slot;
    } catch (const std::exception&) {
        // a name the registry does not know (a malformed tableau) is drawn without a slot
    }
    return plot::palette_color(slot);
}

}  // namespace phasespace::figure

#pragma once
// Time panels: the energy E / E_0 or the position q of the first spring against time.

#include <vector>

#include "figure/panel.h"
#include "plot/theme.h"

namespace phasespace::figure {

/// The energy panel (`energy`) or position panel `in` of the runs `runs`. In an animation
/// (`animation` not null) curves under fixed axes grow in pieces and *finished is lowered to
/// the pieces no later frame changes.
plot::Panel time_panel(const PanelInstance& in, const std::vector<sim::BatchRun>& runs,
                       const plot::Theme& theme, bool energy, const scene::Animation* animation,
                       int* finished);

}  // namespace phasespace::figure

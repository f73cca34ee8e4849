#pragma once
// Phase panels: orbits (q, v) of every run a panel shows, with the overlays the scene asks for.

#include <vector>

#include "figure/panel.h"
#include "plot/theme.h"

namespace phasespace::figure {

/// The phase panel `in` of the runs `runs`. In an animation (`animation` not null) growing
/// orbits are drawn in pieces and *finished is lowered to the pieces no later frame changes.
plot::Panel phase_panel(const PanelInstance& in, const std::vector<sim::BatchRun>& runs,
                        const plot::Theme& theme, const scene::Animation* animation, int* finished);

}  // namespace phasespace::figure

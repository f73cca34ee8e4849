#pragma once
// Convergence panels: each scheme's global error at time T against dt on log axes, with the
// fitted slope (its measured order) in the legend.

#include "figure/panel.h"
#include "plot/theme.h"

namespace phasespace::figure {

/// The convergence panel `in` of scene `s`, on its first spring from its first initial state.
plot::Panel convergence_panel(const scene::Scene& s, const PanelInstance& in,
                              const plot::Theme& theme);

}  // namespace phasespace::figure

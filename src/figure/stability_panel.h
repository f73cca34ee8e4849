#pragma once
// Stability panels: each scheme's region |R(lambda dt)| <= 1 in the complex plane, with the
// scene's springs at z = +-i omega dt.

#include "figure/panel.h"
#include "plot/theme.h"

namespace phasespace::figure {

/// The stability panel `in` of scene `s`.
plot::Panel stability_panel(const scene::Scene& s, const PanelInstance& in,
                            const plot::Theme& theme);

}  // namespace phasespace::figure

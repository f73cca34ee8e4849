#pragma once
// Panels that sweep omega dt on the undamped spring: each scheme's spectral radius and period
// error against omega dt with its stability limit marked, and the step matrix's eigenvalues in
// the complex plane as omega dt grows.

#include "figure/panel.h"
#include "plot/theme.h"

namespace phasespace::figure {

/// kind = "spectral-radius" (`period` false) or "period-error" (`period` true).
plot::Panel sweep_panel(const PanelInstance& in, const plot::Theme& theme, bool period);

/// kind = "eigenvalues".
plot::Panel eigenvalue_panel(const PanelInstance& in, const plot::Theme& theme);

}  // namespace phasespace::figure

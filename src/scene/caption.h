#pragma once
// Numbers in titles, subtitles and axis labels filled from the scene's run: a caption says
// "{steps} steps" and the run decides the count, so that no number is typed by hand.
// The placeholders and their formats are documented in assets/docs/scene-format.md
// ("Numbers in titles").

#include <string>
#include <vector>

#include "scene/scene.h"

namespace phasespace::scene {

/// One placeholder: its name and what it is, for the docs and `--help`.
struct CaptionField {
    const char* name;
    const char* meaning;
};

/// The placeholders fill_caption knows, in documentation order.
const std::vector<CaptionField>& caption_fields();

/// The value of placeholder `name` for the runs of `scene` at time steps `dts` (the first is
/// used; "dt" lists them all), or false when `name` is not a placeholder.
bool caption_value(const Scene& scene, const std::vector<double>& dts, const std::string& name,
                   double& value);

/// `text` with every placeholder "{name}" or "{name:.Nf}" / "{name:.Ng}" / "{name:.Ne}" (N a
/// digit) replaced by its value for the runs of `scene` at `dts`. A brace group that follows a
/// letter, '^' or '_' is markup ("\dot{q}", "10^{-3}") and is kept, as is one whose name is not
/// a placeholder. `where` names the key for the error an unknown format raises (InvalidInput).
/// `panel_limits`: a panel's x_limits and y_limits for the placeholders x_min, x_max, y_min,
/// y_max (null outside a panel, or for a panel without them: those placeholders are an error).
std::string fill_caption(const std::string& text, const Scene& scene,
                         const std::vector<double>& dts, const std::string& where,
                         const Panel* panel_limits = nullptr);

/// A number as a caption prints it by default: an integer without decimals, otherwise 4
/// significant digits without trailing zeros.
std::string caption_number(double x);

}  // namespace phasespace::scene

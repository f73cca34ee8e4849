#include "figure/scene_figure.h"

#include <algorithm>
#include <cstdio>

#include "figure/convergence_panel.h"
#include "figure/panel.h"
#include "figure/phase_panel.h"
#include "figure/samples.h"
#include "figure/stability_panel.h"
#include "figure/time_panel.h"
#include "plot/theme.h"
#include "scene/caption.h"

namespace phasespace::figure {
namespace {

/// An animation's running time label "t = ... s" on the first panel: top right, unless the
/// legend is there.
void add_time_label(plot::Panel& first, const std::vector<sim::BatchRun>& runs,
                    const plot::Theme& theme) {
    double now = 0;
    for (const sim::BatchRun& r : runs) {
        const Samples t(r);
        if (t.samples() > 0) now = std::max(now, t.t(t.last()));
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "t = %.2f s", now);
    const bool top = !first.legend || first.legend_corner != plot::Corner::top_right;
    first.notes.push_back({buf,
                           {0.97, top ? 0.04 : 0.96},
                           false,
                           text::HAlign::right,
                           top ? text::VAlign::top : text::VAlign::bottom,
                           theme.text,
                           0});
}

}  // namespace

plot::Theme scene_theme(const scene::Scene& s) {
    switch (s.figure.theme) {
        case scene::Theme::dark:
            return plot::make_theme("dark");
        case scene::Theme::transparent:
            return plot::make_theme("transparent");
        case scene::Theme::light:
            break;
    }
    return plot::make_theme("light");
}

SceneFigure build_scene_figure(const scene::Scene& s, const std::vector<sim::BatchRun>& runs) {
    const plot::Theme theme = scene_theme(s);
    const scene::Animation* animation = s.animation ? &*s.animation : nullptr;
    SceneFigure out;
    out.figure.title = scene::fill_caption(s.figure.title, s, s.sim.dt, "figure.title");
    out.figure.subtitle = scene::fill_caption(s.figure.subtitle, s, s.sim.dt, "figure.subtitle");
    out.figure.rows = s.figure.rows;
    out.figure.columns = s.figure.columns;
    out.figure.share_x = s.figure.share_x;
    out.figure.share_y = s.figure.share_y;
    for (const PanelInstance& in : expand_panels(s)) {
        switch (in.spec.kind) {
            case scene::PanelKind::phase:
                out.figure.panels.push_back(
                    phase_panel(in, runs, theme, animation, &out.finished_pieces));
                break;
            case scene::PanelKind::energy:
            case scene::PanelKind::position:
                out.figure.panels.push_back(time_panel(in, runs, theme,
                                                       in.spec.kind == scene::PanelKind::energy,
                                                       animation, &out.finished_pieces));
                break;
            case scene::PanelKind::stability:
                out.figure.panels.push_back(stability_panel(s, in, theme));
                break;
            case scene::PanelKind::convergence:
                out.figure.panels.push_back(convergence_panel(s, in, theme));
                break;
        }
        out.contents.push_back({in.spec.kind, in.schemes, in.dts});
    }
    // An animation's legend stays in its panel kind's corner: moving to where fewer curves
    // are would make it jump between frames, and a frame must not depend on dropped samples.
    if (s.animation) {
        for (plot::Panel& p : out.figure.panels) p.legend_moves = false;
    }
    if (s.animation && s.animation->label && !out.figure.panels.empty())
        add_time_label(out.figure.panels.front(), runs, theme);
    return out;
}

}  // namespace phasespace::figure

#include "figure/scene_figure.h"

#include <algorithm>
#include <cstdio>

#include "figure/convergence_panel.h"
#include "figure/panel.h"
#include "figure/phase_panel.h"
#include "figure/samples.h"
#include "figure/stability_panel.h"
#include "figure/sweep_panel.h"
#include "figure/time_panel.h"
#include "plot/theme.h"
#include "scene/caption.h"

namespace phasespace::figure {

double shown_time(const std::vector<sim::BatchRun>& runs) {
    double now = 0;
    for (const sim::BatchRun& r : runs) {
        if (r.cut_time >= 0) {
            now = std::max(now, r.cut_time);  // a frame: its exact time
            continue;
        }
        const Samples t(r);
        if (t.samples() > 0) now = std::max(now, t.t(t.last()));
    }
    return now;
}

std::string time_label(double t) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "t = %.2f s", t);
    return buf;
}

namespace {

/// An animation's running time label "t = ... s" on the first panel: top right, unless the
/// legend is there.
void add_time_label(plot::Panel& first, const scene::Scene& s,
                    const std::vector<sim::BatchRun>& runs, const plot::Theme& theme) {
    // a still of whole runs shows the time the scene asks for (sim.duration), as the frame of
    // that time does, not round(duration / dt) dt
    const bool cut = std::any_of(runs.begin(), runs.end(),
                                 [](const sim::BatchRun& r) { return r.cut_time >= 0; });
    const double now = !cut && s.sim.duration ? *s.sim.duration : shown_time(runs);
    const std::string buf = time_label(now);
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
        case scene::Theme::transparent_light:
            return plot::make_theme("transparent-light");
        case scene::Theme::transparent_dark:
            return plot::make_theme("transparent-dark");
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
            case scene::PanelKind::spectral_radius:
            case scene::PanelKind::period_error:
                out.figure.panels.push_back(
                    sweep_panel(in, theme, in.spec.kind == scene::PanelKind::period_error));
                break;
            case scene::PanelKind::eigenvalues:
                out.figure.panels.push_back(eigenvalue_panel(in, theme));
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
        add_time_label(out.figure.panels.front(), s, runs, theme);
    return out;
}

}  // namespace phasespace::figure

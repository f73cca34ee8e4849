#include "figure/panel.h"

#include <algorithm>
#include <cstdio>

#include "core/format.h"
#include "figure/schemes.h"

namespace phasespace::figure {
namespace {

std::string expand(std::string title, const std::string& scheme, const std::string& dt) {
    auto replace = [&](const std::string& key, const std::string& value) {
        for (std::size_t at; (at = title.find(key)) != std::string::npos;) {
            title.replace(at, key.size(), value);
        }
    };
    replace("{scheme}", scheme);
    replace("{dt}", dt);
    return title;
}

/// The earliest step at which any spring of the run became non-finite (-1: none).
std::int64_t first_nonfinite(const sim::RunResult& r) {
    std::int64_t first = -1;
    for (std::int64_t st : r.nonfinite_step) {
        if (st >= 0 && (first < 0 || st < first)) first = st;
    }
    return first;
}

}  // namespace

std::vector<PanelInstance> expand_panels(const scene::Scene& s) {
    std::vector<scene::Panel> specs = s.panels;
    if (specs.empty()) {
        scene::Panel p;
        p.repeat = scene::Repeat::scheme;
        p.title = "{scheme}";
        p.overlays = {scene::Overlay::exact, scene::Overlay::start_end};
        specs.push_back(p);
    }
    std::vector<PanelInstance> out;
    for (const scene::Panel& p : specs) {
        const std::vector<std::string> schemes = p.schemes.empty() ? s.sim.schemes : p.schemes;
        const std::vector<double> dts = p.dt.empty() ? s.sim.dt : p.dt;
        const std::string one_dt = dts.size() == 1 ? dt_text(dts[0]) : "";
        switch (p.repeat) {
            case scene::Repeat::none:
                out.push_back({p, schemes, dts, expand(p.title, "", one_dt)});
                break;
            case scene::Repeat::scheme:
                for (const auto& sc : schemes)
                    out.push_back({p, {sc}, dts, expand(p.title, scheme_title(sc), one_dt)});
                break;
            case scene::Repeat::dt:
                for (double dt : dts)
                    out.push_back({p, schemes, {dt}, expand(p.title, "", dt_text(dt))});
                break;
            case scene::Repeat::scheme_dt:
                for (const auto& sc : schemes)
                    for (double dt : dts)
                        out.push_back(
                            {p, {sc}, {dt}, expand(p.title, scheme_title(sc), dt_text(dt))});
                break;
        }
    }
    return out;
}

plot::Panel titled_panel(const PanelInstance& in, const std::string& x_label,
                         const std::string& y_label) {
    plot::Panel p;
    p.title = in.title;
    p.x.label = in.spec.x_label.empty() ? x_label : in.spec.x_label;
    p.y.label = in.spec.y_label.empty() ? y_label : in.spec.y_label;
    p.legend = in.spec.legend;
    return p;
}

bool has(const scene::Panel& p, scene::Overlay o) {
    return std::find(p.overlays.begin(), p.overlays.end(), o) != p.overlays.end();
}

const sim::BatchRun* find_run(const std::vector<sim::BatchRun>& runs, const std::string& scheme,
                              double dt) {
    for (const sim::BatchRun& r : runs) {
        if (r.spec.scheme->info().name == scheme && r.spec.dt == dt) return &r;
    }
    return nullptr;
}

const sim::BatchRun* first_run(const PanelInstance& in, const std::vector<sim::BatchRun>& runs) {
    for (const auto& sc : in.schemes)
        for (double dt : in.dts)
            if (const sim::BatchRun* r = find_run(runs, sc, dt)) return r;
    return nullptr;
}

std::string dt_text(double dt) { return format_number(dt); }

std::string run_label(const PanelInstance& in, const std::string& scheme, double dt) {
    return scheme_title(scheme) + (in.dts.size() > 1 ? ", \\Delta t = " + dt_text(dt) : "");
}

std::pair<double, double> limits_or(const std::optional<std::array<double, 2>>& limits,
                                    std::pair<double, double> fallback) {
    return limits ? std::pair{(*limits)[0], (*limits)[1]} : fallback;
}

void note_divergence(plot::Panel& p, const std::string& scheme, const sim::BatchRun& run, double x,
                     text::HAlign halign, plot::Color color) {
    if (run.result.diverged() == 0) return;
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s diverged at t = %.4g s", scheme_title(scheme).c_str(),
                  static_cast<double>(first_nonfinite(run.result)) * run.spec.dt);
    p.notes.push_back({buf,
                       {x, 0.96 - 0.07 * static_cast<double>(p.notes.size())},
                       false,
                       halign,
                       text::VAlign::bottom,
                       color,
                       0});
}

}  // namespace phasespace::figure

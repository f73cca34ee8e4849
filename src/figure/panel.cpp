#include "figure/panel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/format.h"
#include "figure/schemes.h"
#include "scene/caption.h"

namespace phasespace::figure {
namespace {

/// A panel's title or axis label: "{scheme}" replaced by the scheme's title, the other
/// placeholders filled from the runs at `dts` (scene/caption.h).
std::string expand(std::string title, const std::string& scheme, const scene::Scene& s,
                   const scene::Panel& p, const std::vector<double>& dts,
                   const std::string& where) {
    for (std::size_t at; (at = title.find("{scheme}")) != std::string::npos;) {
        title.replace(at, 8, scheme);
    }
    return scene::fill_caption(title, s, dts, where, &p);
}

/// The instance of panel `index` for `schemes` at `dts`, its title and labels filled.
PanelInstance instance(const scene::Scene& s, const scene::Panel& p, std::size_t index,
                       std::vector<std::string> schemes, std::vector<double> dts,
                       const std::string& scheme_title_text) {
    const std::string key = "panel." + std::to_string(index) + ".";
    PanelInstance in{p, std::move(schemes), std::move(dts), {}};
    in.title = expand(p.title, scheme_title_text, s, p, in.dts, key + "title");
    in.spec.x_label = expand(p.x_label, scheme_title_text, s, p, in.dts, key + "x_label");
    in.spec.y_label = expand(p.y_label, scheme_title_text, s, p, in.dts, key + "y_label");
    return in;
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
    for (std::size_t index = 0; index < specs.size(); ++index) {
        const scene::Panel& p = specs[index];
        const std::vector<std::string> schemes = p.schemes.empty() ? s.sim.schemes : p.schemes;
        const std::vector<double> dts = p.dt.empty() ? s.sim.dt : p.dt;
        switch (p.repeat) {
            case scene::Repeat::none:
                out.push_back(instance(s, p, index, schemes, dts, ""));
                break;
            case scene::Repeat::scheme:
                for (const auto& sc : schemes)
                    out.push_back(instance(s, p, index, {sc}, dts, scheme_title(sc)));
                break;
            case scene::Repeat::dt:
                for (double dt : dts) out.push_back(instance(s, p, index, schemes, {dt}, ""));
                break;
            case scene::Repeat::scheme_dt:
                for (const auto& sc : schemes)
                    for (double dt : dts)
                        out.push_back(instance(s, p, index, {sc}, {dt}, scheme_title(sc)));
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
    switch (in.spec.raster) {
        case scene::Raster::always:
            p.raster = render::RegionRaster::always;
            break;
        case scene::Raster::never:
            p.raster = render::RegionRaster::never;
            break;
        case scene::Raster::automatic:
            p.raster = render::RegionRaster::automatic;
            break;
    }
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

DrawMode draw_mode(const scene::Panel& spec, double omega, double sample_dt) {
    switch (spec.draw) {
        case scene::Draw::lines:
            return {true, false};
        case scene::Draw::markers:
            return {false, true};
        case scene::Draw::both:
        case scene::Draw::density:  // time panels do not take it (scene/parse_panel.cpp)
            return {true, true};
        case scene::Draw::automatic:
            break;
    }
    const double per_period = 2 * std::numbers::pi / (omega * sample_dt);
    if (per_period < scene::kMarkersBelowSamplesPerPeriod) return {false, true};
    return {true, false};
}

double fastest_omega(const sim::Ensemble& e) {
    double w = 0;
    for (std::size_t i = 0; i < e.size(); ++i) w = std::max(w, std::sqrt(e.k[i] / e.m[i]));
    return w;
}

plot::Markers iterate_markers(std::vector<glm::dvec2> points, plot::Color color, float size,
                              std::string label) {
    plot::Markers mk;
    mk.points = std::move(points);
    mk.style = {render::MarkerShape::disc, size, color, {0, 0, 0, 0}, 0};
    mk.label = std::move(label);
    return mk;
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

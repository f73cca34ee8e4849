// Scenes back to TOML: every value written, so that the file parses to the same Scene.

#include <string>
#include <vector>

#include "scene/names.h"
#include "scene/scene.h"
#include "toml/text.h"

namespace phasespace::scene {
namespace {

std::string numbers(const std::vector<double>& xs) {
    std::string out = "[";
    for (std::size_t i = 0; i < xs.size(); ++i) out += (i ? ", " : "") + tomlio::toml_number(xs[i]);
    return out + "]";
}

std::string pair(const std::array<double, 2>& a) {
    std::string out = "[";  // piecewise: GCC 12 -O3 warns falsely (-Wrestrict) on "[" + string
    out += tomlio::toml_number(a[0]);
    out += ", ";
    out += tomlio::toml_number(a[1]);
    return out + "]";
}

std::string strings(const std::vector<std::string>& xs) {
    std::string out = "[";
    for (std::size_t i = 0; i < xs.size(); ++i) out += (i ? ", " : "") + tomlio::toml_string(xs[i]);
    return out + "]";
}

std::string boolean(bool b) { return b ? "true" : "false"; }

std::string quoted(std::string_view name) { return tomlio::toml_string(name); }

/// Appends "key = value\n".
void line(std::string& out, std::string_view key, const std::string& value) {
    out += key;
    out += " = ";
    out += value;
    out += '\n';
}

void write_figure(std::string& out, const Figure& f) {
    out += "[figure]\n";
    line(out, "title", tomlio::toml_string(f.title));
    line(out, "subtitle", tomlio::toml_string(f.subtitle));
    if (f.size_pt) {
        line(out, "size",
             tomlio::toml_string(tomlio::toml_number((*f.size_pt)[0]) + "pt x " +
                                 tomlio::toml_number((*f.size_pt)[1]) + "pt"));
    } else {
        line(out, "width", std::to_string(f.width));
        line(out, "height", std::to_string(f.height));
    }
    if (f.dpi) {
        line(out, "dpi", tomlio::toml_number(*f.dpi));
    } else {
        line(out, "scale", tomlio::toml_number(f.scale));
    }
    if (f.format) line(out, "format", quoted(kFormatNames.name_of(*f.format)));
    line(out, "theme", quoted(kThemeNames.name_of(f.theme)));
    line(out, "samples", std::to_string(f.samples));
    line(out, "rows", std::to_string(f.rows));
    line(out, "columns", std::to_string(f.columns));
    line(out, "share_x", boolean(f.share_x));
    line(out, "share_y", boolean(f.share_y));
    if (!f.output.empty()) line(out, "output", tomlio::toml_string(f.output));
}

void write_model(std::string& out, const Model& m) {
    out += "\n[model]\n";
    line(out, "m", numbers(m.m));
    line(out, "k", numbers(m.k));
    line(out, "c", numbers(m.c));
    if (m.force == "linear" && !m.drive) return;  // the linear model's keys only, as before
    line(out, "force", tomlio::toml_string(m.force));
    std::string params = "{", drive = "{";
    for (const auto& [name, values] : m.params) {
        const bool driven = m.drive && (name == "F0" || name == "Omega");
        std::string& into = driven ? drive : params;
        if (into.size() > 1) into += ", ";
        into += name;
        into += " = ";
        into += numbers(values);
    }
    if (params.size() > 1) line(out, "params", params + " }");
    if (m.drive) line(out, "drive", drive + " }");
}

/// Only the keys the kind uses (the file would refuse the others).
void write_initial(std::string& out, const Initial& in) {
    out += "\n[initial]\n";
    line(out, "kind", quoted(kInitialKindNames.name_of(in.kind)));
    switch (in.kind) {
        case InitialKind::single:
            line(out, "q0", tomlio::toml_number(in.q0));
            line(out, "v0", tomlio::toml_number(in.v0));
            break;
        case InitialKind::ring:
        case InitialKind::disk:
            line(out, "q0", tomlio::toml_number(in.q0));
            line(out, "v0", tomlio::toml_number(in.v0));
            line(out, "n", std::to_string(in.n));
            line(out, "radius", tomlio::toml_number(in.radius));
            line(out, "radius_v", tomlio::toml_number(in.radius_v));
            break;
        case InitialKind::grid:
            line(out, "nq", std::to_string(in.nq));
            line(out, "nv", std::to_string(in.nv));
            line(out, "q_range", pair(in.q_range));
            line(out, "v_range", pair(in.v_range));
            break;
        case InitialKind::line:
            line(out, "n", std::to_string(in.n));
            line(out, "from", pair(in.from));
            line(out, "to", pair(in.to));
            break;
        case InitialKind::random:
            line(out, "n", std::to_string(in.n));
            line(out, "q_range", pair(in.q_range));
            line(out, "v_range", pair(in.v_range));
            line(out, "seed", std::to_string(in.seed));
            break;
    }
}

void write_sim(std::string& out, const Simulation& sim) {
    out += "\n[sim]\n";
    line(out, "schemes", strings(sim.schemes));
    line(out, "dt", numbers(sim.dt));
    if (sim.duration) {
        line(out, "duration", tomlio::toml_number(*sim.duration));
    } else {
        line(out, "steps", std::to_string(sim.steps));
    }
    line(out, "every", std::to_string(sim.every));
    line(out, "threads", std::to_string(sim.threads));
    line(out, "memory_budget", std::to_string(sim.memory_budget));
    line(out, "work_budget", tomlio::toml_number(sim.work_budget));
    line(out, "output_budget", std::to_string(sim.output_budget));
    if (sim.newton_tolerance != 1e-12)
        line(out, "newton_tolerance", tomlio::toml_number(sim.newton_tolerance));
    if (sim.newton_iterations != 50)
        line(out, "newton_iterations", std::to_string(sim.newton_iterations));
}

/// Only the keys the kind uses (the file would refuse the others).
void write_panel(std::string& out, const Panel& p) {
    out += "\n[[panel]]\n";
    line(out, "kind", quoted(kPanelKindNames.name_of(p.kind)));
    line(out, "repeat", quoted(kRepeatNames.name_of(p.repeat)));
    line(out, "title", tomlio::toml_string(p.title));
    if (!p.schemes.empty()) line(out, "schemes", strings(p.schemes));
    if (!p.dt.empty()) line(out, "dt", numbers(p.dt));
    std::vector<std::string> overlays;
    for (const Overlay o : p.overlays) overlays.emplace_back(kOverlayNames.name_of(o));
    line(out, "overlays", strings(overlays));
    if (p.x_limits) line(out, "x_limits", pair(*p.x_limits));
    if (p.y_limits) line(out, "y_limits", pair(*p.y_limits));
    line(out, "equal_aspect", boolean(p.equal_aspect));
    if (p.kind == PanelKind::energy || p.kind == PanelKind::convergence) {
        line(out, "log_y", boolean(p.log_y));
    }
    line(out, "x_label", tomlio::toml_string(p.x_label));
    line(out, "y_label", tomlio::toml_string(p.y_label));
    line(out, "legend", boolean(p.legend));
    if (p.raster != Raster::automatic) line(out, "raster", quoted(kRasterNames.name_of(p.raster)));
    if (p.kind == PanelKind::phase || p.kind == PanelKind::energy ||
        p.kind == PanelKind::position) {
        line(out, "draw", quoted(kDrawNames.name_of(p.draw)));
    }
    if (p.kind == PanelKind::phase) {
        line(out, "window", quoted(kWindowNames.name_of(p.window)));
        line(out, "color_by", quoted(kColorByNames.name_of(p.color_by)));
        if (p.draw == Draw::density)
            line(out, "density_scale", quoted(kDensityScaleNames.name_of(p.density_log)));
        if (p.draw == Draw::density && p.density_time)
            line(out, "density", quoted(kDensityOfNames.name_of(p.density_time)));
        if (p.wrap_angle) line(out, "wrap_angle", "true");
    }
    if (p.kind == PanelKind::convergence) {
        line(out, "convergence_duration", tomlio::toml_number(p.convergence_duration));
        line(out, "convergence_dt", pair(p.convergence_dt));
        line(out, "convergence_points", std::to_string(p.convergence_points));
    }
    if (p.kind == PanelKind::spectral_radius || p.kind == PanelKind::period_error ||
        p.kind == PanelKind::eigenvalues) {
        line(out, "omega_dt", pair(p.omega_dt));
    }
}

void write_animation(std::string& out, const Animation& a) {
    out += "\n[animation]\n";
    line(out, "fps", tomlio::toml_number(a.fps));
    if (a.duration) line(out, "duration", tomlio::toml_number(*a.duration));
    if (a.frames) line(out, "frames", std::to_string(*a.frames));
    line(out, "time_scale", tomlio::toml_number(a.time_scale));
    if (a.trail) line(out, "trail", tomlio::toml_number(*a.trail));
    line(out, "markers", boolean(a.markers));
    line(out, "label", boolean(a.label));
}

}  // namespace

std::string to_toml(const Scene& s) {
    std::string out;
    write_figure(out, s.figure);
    write_model(out, s.model);
    write_initial(out, s.initial);
    write_sim(out, s.sim);
    for (const Panel& p : s.panels) write_panel(out, p);
    if (s.animation) write_animation(out, *s.animation);
    return out;
}

}  // namespace phasespace::scene

// Scenes: reading files, and what a scene means for the simulation.

#include "scene/scene.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>

#include "core/bounded_read.h"
#include "core/error.h"
#include "scene/parse_impl.h"
#include "sim/registry.h"

namespace phasespace::scene {

namespace {

/// Whether TOML text holds only whitespace and comments (an empty or truncated-to-nothing file).
bool is_blank_toml(std::string_view text) {
    bool comment = false;
    for (const char ch : text) {
        if (ch == '\n') {
            comment = false;
        } else if (!comment) {
            if (ch == '#') {
                comment = true;
            } else if (ch != ' ' && ch != '\t' && ch != '\r') {
                return false;
            }
        }
    }
    return true;
}

}  // namespace

Scene load_scene(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
    const std::string text = read_bounded(path, InputKind::scene);
    if (is_blank_toml(text)) {
        throw InvalidInput(path.string() +
                           ": the scene file is empty (no tables or keys; see "
                           "assets/docs/scene-format.md)");
    }
    return parse_scene(text, path, overrides);
}

std::vector<std::string> lecture_scheme_names() {
    std::vector<std::string> names;
    for (const sim::SchemePtr& s : sim::lecture_schemes()) names.push_back(s->info().name);
    return names;
}

std::size_t state_count(const Scene& scene) {
    return static_cast<std::size_t>(detail::state_count(scene.initial));
}

std::vector<sim::PhasePoint> initial_states(const Scene& scene) {
    const Initial& in = scene.initial;
    const sim::PhaseBox box{in.q_range[0], in.q_range[1], in.v_range[0], in.v_range[1]};
    switch (in.kind) {
        case InitialKind::single:
            return {{in.q0, in.v0}};
        case InitialKind::ring:
            return sim::ring_points(in.n, {in.q0, in.v0}, in.radius, in.radius_v);
        case InitialKind::disk:
            return sim::disk_points(in.n, {in.q0, in.v0}, in.radius, in.radius_v);
        case InitialKind::grid:
            return sim::grid_points(in.nq, in.nv, box);
        case InitialKind::line:
            return sim::segment_points(in.n, {in.from[0], in.from[1]}, {in.to[0], in.to[1]});
        case InitialKind::random:
            return sim::random_points(in.n, in.seed, box);
    }
    return {};
}

sim::ForcePtr Model::force_law() const {
    std::vector<std::string> names;
    for (const auto& [name, values] : params) {
        if (!drive || (name != "F0" && name != "Omega")) names.push_back(name);
    }
    if (force == "linear" && !drive) return nullptr;
    return sim::ForceLaw::make(force, names, drive);
}

std::vector<double> Model::param_values(const sim::ForceParam& p) const {
    for (const auto& [name, values] : params)
        if (name == p.name) return values;
    return {p.default_value};
}

double Model::combinations() const {
    double n = static_cast<double>(m.size()) * static_cast<double>(k.size()) *
               static_cast<double>(c.size());
    for (const auto& [name, values] : params) n *= static_cast<double>(values.size());
    return n;
}

sim::Ensemble make_ensemble(const Scene& scene) {
    const sim::ForcePtr law = scene.model.force_law();
    if (!law) {
        return sim::make_ensemble(initial_states(scene), scene.model.m, scene.model.k,
                                  scene.model.c, scene.sim.memory_budget);
    }
    std::vector<std::vector<double>> columns;
    for (const sim::ForceParam& p : law->params()) columns.push_back(scene.model.param_values(p));
    return sim::make_ensemble(initial_states(scene), scene.model.m, scene.model.k, scene.model.c,
                              law, columns, scene.sim.memory_budget);
}

sim::RunParams run_params(const Scene& scene, double dt) {
    sim::RunParams p;
    p.dt = dt;
    p.steps = scene.sim.duration ? std::llround(*scene.sim.duration / dt) : scene.sim.steps;
    p.every = scene.sim.every;
    p.threads = scene.sim.threads;
    p.newton_tolerance = scene.sim.newton_tolerance;
    p.newton_iterations = scene.sim.newton_iterations;
    p.memory_budget = scene.sim.memory_budget;
    return p;
}

bool streams_density(const Scene& s) {
    bool any = false;
    for (const Panel& p : s.panels) {
        switch (p.kind) {
            case PanelKind::phase:
                if (p.draw != Draw::density) return false;
                // a still's window = "orbits" is fitted to every sample
                if (p.window == Window::orbits && !s.animation && !(p.x_limits && p.y_limits))
                    return false;
                any = true;
                break;
            case PanelKind::energy:
            case PanelKind::position:
                return false;
            default:
                break;  // drawn from the scene, not from its runs
        }
    }
    return any;  // no panels: a phase panel of lines per scheme
}

}  // namespace phasespace::scene

// [[panel]]: one panel or a family of them, checked against the tables read before.

#include <algorithm>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/format.h"
#include "scene/names.h"
#include "scene/parse_impl.h"
#include "sim/force.h"
#include "sim/registry.h"

namespace phasespace::scene::detail {
namespace {

constexpr std::string_view kPanelKeys[] = {"kind",
                                           "repeat",
                                           "title",
                                           "schemes",
                                           "dt",
                                           "overlays",
                                           "x_limits",
                                           "y_limits",
                                           "equal_aspect",
                                           "log_y",
                                           "x_label",
                                           "y_label",
                                           "legend",
                                           "raster",
                                           "draw",
                                           "window",
                                           "color_by",
                                           "density_scale",
                                           "density",
                                           "wrap_angle",
                                           "convergence_duration",
                                           "convergence_dt",
                                           "convergence_points",
                                           "omega_dt"};

/// The kinds that sweep omega dt on the undamped spring.
bool sweeps(PanelKind kind) {
    return kind == PanelKind::spectral_radius || kind == PanelKind::period_error ||
           kind == PanelKind::eigenvalues;
}

/// The canonical registry name of `name`, or empty when it is not a scheme.
std::string canonical_scheme(const std::string& name) {
    try {
        return sim::find_scheme(name)->info().name;
    } catch (const InvalidInput&) {
        return {};
    }
}

/// "\"phase\"": the panel's kind for messages.
std::string kind_text(PanelKind kind) {
    std::string out = "\"";  // piecewise: GCC 12 -O3 warns falsely (-Wrestrict) on "x" + string
    out += kPanelKindNames.name_of(kind);
    return out + "\"";
}

/// Refuses the keys of other kinds (log_y, convergence_*).
void check_kind_keys(const Reader& r, const Table& t, PanelKind kind) {
    const std::string kind_name = kind_text(kind);
    const auto only_with = [&](const char* key, bool allowed, const char* kinds) {
        if (const auto* n = t.get(key); n && !allowed) {
            r.fail(
                *n, t.key(key),
                std::string("only used with kind = ") + kinds + ", not with kind = " + kind_name);
        }
    };
    const bool energy_like = kind == PanelKind::energy || kind == PanelKind::convergence;
    const bool convergence = kind == PanelKind::convergence;
    only_with("log_y", energy_like, "\"energy\" or \"convergence\"");
    const bool curves =
        kind == PanelKind::phase || kind == PanelKind::energy || kind == PanelKind::position;
    only_with("draw", curves, "\"phase\", \"energy\" or \"position\"");
    only_with("window", kind == PanelKind::phase, "\"phase\"");
    only_with("color_by", kind == PanelKind::phase, "\"phase\"");
    only_with("wrap_angle", kind == PanelKind::phase, "\"phase\"");
    only_with("convergence_duration", convergence, "\"convergence\"");
    only_with("convergence_dt", convergence, "\"convergence\"");
    only_with("convergence_points", convergence, "\"convergence\"");
    only_with("omega_dt", sweeps(kind), "\"spectral-radius\", \"period-error\" or \"eigenvalues\"");
}

/// schemes: registry names; a subset of sim.schemes unless the kind runs its own
/// (stability, convergence).
std::vector<std::string> read_panel_schemes(const Reader& r, const Table& t, const toml::node& n,
                                            PanelKind kind, const Scene& scene) {
    const toml::array* a = n.as_array();
    if (!a) r.expected(n, t.key("schemes"), "an array of scheme names");
    if (a->empty()) {
        r.fail(n, t.key("schemes"),
               "must name at least one scheme (leave it out for all of sim.schemes)");
    }
    const bool any_scheme =
        kind == PanelKind::stability || kind == PanelKind::convergence || sweeps(kind);
    std::vector<std::string> out;
    for (std::size_t i = 0; i < a->size(); ++i) {
        const std::string k = t.key("schemes") + "[" + std::to_string(i) + "]";
        const std::string name = r.string((*a)[i], k);
        check_no_control(r, (*a)[i], k, name);
        const std::string canonical = canonical_scheme(name);
        if (any_scheme) {
            try {
                (void)sim::find_scheme(name);
            } catch (const InvalidInput& e) {
                r.fail((*a)[i], k, e.what());
            }
        } else if (std::find(scene.sim.schemes.begin(), scene.sim.schemes.end(), canonical) ==
                   scene.sim.schemes.end()) {
            std::string list;
            for (const auto& s : scene.sim.schemes) list += (list.empty() ? "" : ", ") + s;
            r.fail((*a)[i], k, "scheme '" + name + "' is not in sim.schemes (" + list + ")");
        }
        if (std::find(out.begin(), out.end(), canonical) != out.end()) {
            r.fail((*a)[i], k, "scheme '" + name + "' is listed twice");
        }
        out.push_back(canonical);
    }
    return out;
}

/// dt: a subset of sim.dt.
std::vector<double> read_panel_dt(const Reader& r, const Table& t, const toml::node& n,
                                  const Scene& scene) {
    std::vector<double> dt = read_values(r, n, t.key("dt"), Sign::positive, false);
    for (std::size_t i = 0; i < dt.size(); ++i) {
        const toml::node& e = n.is_array() ? *n.as_array()->get(i) : n;
        const std::string k =
            n.is_array() ? t.key("dt") + "[" + std::to_string(i) + "]" : t.key("dt");
        if (std::find(scene.sim.dt.begin(), scene.sim.dt.end(), dt[i]) == scene.sim.dt.end()) {
            r.fail(e, k,
                   "dt = " + format_number(dt[i]) + " is not in sim.dt (" +
                       number_list(scene.sim.dt) + ")");
        }
        if (std::find(dt.begin(), dt.begin() + i, dt[i]) != dt.begin() + i) {
            r.fail(e, k, "dt = " + format_number(dt[i]) + " is listed twice");
        }
    }
    return dt;
}

/// The phase-portrait overlays: phase panels only, and what each needs of the force law.
void check_portrait_overlay(const Reader& r, const toml::node& n, const std::string& key, Overlay o,
                            PanelKind kind, const Scene& scene) {
    const bool portrait = o == Overlay::equilibria || o == Overlay::nullclines ||
                          o == Overlay::streamlines || o == Overlay::levels ||
                          o == Overlay::separatrices || o == Overlay::reference ||
                          o == Overlay::poincare;
    if (!portrait) return;
    std::string name = "\"";
    name += kOverlayNames.name_of(o);
    name += "\"";
    if (kind != PanelKind::phase) {
        r.fail(n, key, name + " is only drawn on phase panels, not on kind = " + kind_text(kind));
    }
    sim::ForcePtr law = scene.model.force_law();
    if (!law) law = sim::ForceLaw::make("linear");
    std::string force = "force \"";
    force += law->preset() == sim::ForcePreset::expression ? law->formula() : law->name();
    force += "\"";
    if ((o == Overlay::levels || o == Overlay::separatrices) && !law->conservative()) {
        r.fail(n, key,
               name + " needs a force of q alone (an energy), but " + force + " depends on " +
                   (law->depends_on_v() ? "v" : "t"));
    }
    if (o == Overlay::equilibria && law->depends_on_t()) {
        r.fail(n, key,
               name + " needs a force without t (no rest points), but " + force + " depends on t");
    }
    const auto& ps = law->params();
    const bool has_omega = std::any_of(ps.begin(), ps.end(),
                                       [](const sim::ForceParam& p) { return p.name == "Omega"; });
    if (o == Overlay::poincare && !(law->depends_on_t() && has_omega)) {
        r.fail(n, key,
               name +
                   " needs a driven force (drive = { F0, Omega }, or an expression of t with "
                   "a parameter Omega), not " +
                   force);
    }
}

/// overlays: each once, each one the panel and the ensemble can draw.
std::vector<Overlay> read_overlays(const Reader& r, const Table& t, const toml::node& n,
                                   PanelKind kind, const Scene& scene) {
    const toml::array* a = n.as_array();
    if (!a) r.expected(n, t.key("overlays"), "an array of overlay names");
    const bool round_ensemble =
        scene.initial.kind == InitialKind::ring || scene.initial.kind == InitialKind::disk;
    std::vector<Overlay> out;
    for (std::size_t i = 0; i < a->size(); ++i) {
        const std::string k = t.key("overlays") + "[" + std::to_string(i) + "]";
        const Overlay o = r.choice((*a)[i], k, kOverlayNames);
        if (o == Overlay::area && !round_ensemble) {
            r.fail((*a)[i], k,
                   "\"area\" needs a ring or disk ensemble (initial.kind = \"ring\" or "
                   "\"disk\")");
        }
        if (o == Overlay::modified_ellipse && kind != PanelKind::phase &&
            kind != PanelKind::energy) {
            r.fail((*a)[i], k,
                   "\"modified-ellipse\" is only drawn on phase and energy panels, not on kind = " +
                       kind_text(kind));
        }
        if (o == Overlay::energy_sketch && kind != PanelKind::phase) {
            r.fail((*a)[i], k,
                   "\"energy-sketch\" is only drawn on phase panels, not on kind = " +
                       kind_text(kind));
        }
        check_portrait_overlay(r, (*a)[i], k, o, kind, scene);
        if (o == Overlay::final_states && kind != PanelKind::phase) {
            r.fail(
                (*a)[i], k,
                "\"final-states\" is only drawn on phase panels, not on kind = " + kind_text(kind));
        }
        if (std::find(out.begin(), out.end(), o) != out.end()) {
            r.fail((*a)[i], k,
                   "overlay \"" + std::string(kOverlayNames.name_of(o)) + "\" is listed twice");
        }
        out.push_back(o);
    }
    return out;
}

/// Limits, aspect, log scale, labels and legend.
void read_axes(const Reader& r, const Table& t, Panel& p) {
    if (const auto* n = t.get("x_limits")) p.x_limits = r.range(*n, t.key("x_limits"), false);
    if (const auto* n = t.get("y_limits")) p.y_limits = r.range(*n, t.key("y_limits"), false);
    p.equal_aspect = p.kind == PanelKind::phase;
    if (const auto* n = t.get("equal_aspect")) {
        p.equal_aspect = r.boolean(*n, t.key("equal_aspect"));
    }
    p.log_y = p.kind == PanelKind::convergence;  // errors over decades; energy: linear
    if (const auto* n = t.get("log_y")) p.log_y = r.boolean(*n, t.key("log_y"));
    // a log axis has no place for 0 or a negative number
    if (p.log_y && p.y_limits && !((*p.y_limits)[0] > 0)) {
        r.fail(*t.get("y_limits"), t.key("y_limits"),
               "a log axis (log_y = true) needs limits > 0, got min = " +
                   format_number((*p.y_limits)[0]));
    }
    if (const auto* n = t.get("x_label")) p.x_label = r.string(*n, t.key("x_label"));
    if (const auto* n = t.get("y_label")) p.y_label = r.string(*n, t.key("y_label"));
    if (const auto* n = t.get("legend")) p.legend = r.boolean(*n, t.key("legend"));
    if (const auto* n = t.get("draw")) p.draw = r.choice(*n, t.key("draw"), kDrawNames);
    if (const auto* n = t.get("window")) p.window = r.choice(*n, t.key("window"), kWindowNames);
    if (const auto* n = t.get("color_by")) {
        p.color_by = r.choice(*n, t.key("color_by"), kColorByNames);
    }
    if (p.draw == Draw::density && p.kind != PanelKind::phase) {
        r.fail(*t.get("draw"), t.key("draw"),
               "\"density\" is only drawn on phase panels, not on kind = " + kind_text(p.kind));
    }
    if (const auto* n = t.get("wrap_angle")) p.wrap_angle = r.boolean(*n, t.key("wrap_angle"));
    if (const auto* n = t.get("density_scale")) {
        if (p.draw != Draw::density)
            r.fail(*n, t.key("density_scale"), "only used with draw = \"density\"");
        p.density_log = r.choice(*n, t.key("density_scale"), kDensityScaleNames);
    }
    if (const auto* n = t.get("density")) {
        if (p.draw != Draw::density)
            r.fail(*n, t.key("density"), "only used with draw = \"density\"");
        p.density_time = r.choice(*n, t.key("density"), kDensityOfNames);
    }
}

/// The convergence study's duration, dt range and point count.
void read_convergence(const Reader& r, const Table& t, Panel& p) {
    if (const auto* n = t.get("convergence_duration")) {
        p.convergence_duration = r.positive(*n, t.key("convergence_duration"));
    }
    if (const auto* n = t.get("convergence_dt")) {
        const std::string k = t.key("convergence_dt");
        p.convergence_dt = r.range(*n, k, false);
        if (!(p.convergence_dt[0] > 0)) {
            r.fail(*n, k,
                   "expected [min, max] with 0 < min < max, got min = " +
                       format_number(p.convergence_dt[0]));
        }
    }
    if (const auto* n = t.get("convergence_points")) {
        p.convergence_points =
            static_cast<int>(r.integer_in(*n, t.key("convergence_points"), 2, 64));
    }
}

/// The omega dt range of a sweeping panel: [from, to] with 0 <= from < to <= 100.
void read_omega_dt(const Reader& r, const Table& t, Panel& p) {
    if (p.kind == PanelKind::eigenvalues) p.omega_dt = {0, 2.5};
    if (const auto* n = t.get("omega_dt")) {
        const std::string k = t.key("omega_dt");
        p.omega_dt = r.range(*n, k, false);
        if (!(p.omega_dt[0] >= 0) || !(p.omega_dt[1] <= 100)) {
            r.fail(*n, k,
                   "expected [from, to] with 0 <= from < to <= 100, got [" +
                       format_number(p.omega_dt[0]) + ", " + format_number(p.omega_dt[1]) + "]");
        }
    }
}

}  // namespace

Panel read_panel(const Reader& r, const Table& t, const Scene& scene) {
    r.check_keys(t, kPanelKeys, "[[panel]]");
    Panel p;
    if (const auto* n = t.get("kind")) p.kind = r.choice(*n, t.key("kind"), kPanelKindNames);
    check_kind_keys(r, t, p.kind);
    if (const auto* n = t.get("repeat")) p.repeat = r.choice(*n, t.key("repeat"), kRepeatNames);
    if (const auto* n = t.get("title")) p.title = r.string(*n, t.key("title"));
    if (const auto* n = t.get("schemes")) p.schemes = read_panel_schemes(r, t, *n, p.kind, scene);
    if (const auto* n = t.get("dt")) p.dt = read_panel_dt(r, t, *n, scene);
    if (const auto* n = t.get("overlays")) p.overlays = read_overlays(r, t, *n, p.kind, scene);
    read_axes(r, t, p);
    read_convergence(r, t, p);
    read_omega_dt(r, t, p);
    if (const auto* n = t.get("raster")) p.raster = r.choice(*n, t.key("raster"), kRasterNames);
    return p;
}

}  // namespace phasespace::scene::detail

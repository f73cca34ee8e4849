#include "scene/caption.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <optional>

#include "core/error.h"

namespace phasespace::scene {
namespace {

double min_of(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }
double max_of(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

/// The number of springs make_ensemble builds, without building it.
double spring_count(const Scene& s) {
    return static_cast<double>(state_count(s)) * s.model.combinations();
}

/// Strips trailing zeros (and a trailing point) from a printf "%f"/"%g" text.
std::string trim_zeros(std::string t) {
    if (t.find('.') == std::string::npos || t.find('e') != std::string::npos) return t;
    while (t.back() == '0') t.pop_back();
    if (t.back() == '.') t.pop_back();
    return t;
}

}  // namespace

const std::vector<CaptionField>& caption_fields() {
    static const std::vector<CaptionField> fields = {
        {"dt", "the time step [s] (the panel's; several are listed)"},
        {"steps", "steps per run: round(sim.duration / dt), or sim.steps"},
        {"duration", "simulated time steps x dt [s]"},
        {"every", "sim.every"},
        {"springs", "the number of springs in the ensemble"},
        {"m", "the first spring's mass [kg]"},
        {"k", "the first spring's stiffness [N/m]"},
        {"c", "the first spring's damping [N s/m]"},
        {"m_min", "the smallest mass [kg]"},
        {"m_max", "the largest mass [kg]"},
        {"k_min", "the smallest stiffness [N/m]"},
        {"k_max", "the largest stiffness [N/m]"},
        {"c_min", "the smallest damping [N s/m]"},
        {"c_max", "the largest damping [N s/m]"},
        {"zeta", "the first spring's damping ratio c / (2 sqrt(k m))"},
        {"omega", "the first spring's natural frequency sqrt(k/m) [1/s]"},
        {"omega_dt", "omega x dt"},
        {"period", "the first spring's undamped period 2 pi / omega [s]"},
        {"periods", "duration / period"},
        {"q0", "the initial position [m]: a ring's or disk's centre, else the first state's"},
        {"v0", "the initial velocity [m/s]: a ring's or disk's centre, else the first state's"},
        {"energy_factor",
         "1 + dt^2 k/m: forward Euler multiplies the undamped first spring's energy by it each "
         "step, backward Euler divides it"},
        {"fe_growth",
         "|1 + lambda dt| for the first spring's eigenvalue lambda: the factor by which forward "
         "Euler's orbit radius grows (> 1) or shrinks each step"},
        {"fps", "[animation] fps (0 without an animation)"},
        {"<param>",
         "a force parameter by its name (beta, g, L, mu, F0, Omega, ...): its first value"},
        {"x_min", "the panel's x_limits[0] (panel captions of a panel with x_limits)"},
        {"x_max", "the panel's x_limits[1]"},
        {"y_min", "the panel's y_limits[0] (panel captions of a panel with y_limits)"},
        {"y_max", "the panel's y_limits[1]"},
    };
    return fields;
}

namespace {

/// The first value of the force law's parameter `name` (the file's, else its default).
bool force_param_value(const Scene& s, const std::string& name, double& value) {
    if (s.model.force == "linear" && !s.model.drive) return false;
    const sim::ForcePtr law = s.model.force_law();
    for (const sim::ForceParam& p : law->params())
        if (p.name == name) {
            value = s.model.param_values(p).front();
            return true;
        }
    return false;
}

}  // namespace

bool caption_value(const Scene& s, const std::vector<double>& dts, const std::string& name,
                   double& value) {
    const double dt = dts.empty() ? s.sim.dt.front() : dts.front();
    const double m = s.model.m.front(), k = s.model.k.front(), c = s.model.c.front();
    const double omega = std::sqrt(k / m);
    const auto steps = [&] { return static_cast<double>(run_params(s, dt).steps); };
    // a ring's or disk's centre as [initial] gives it (its first state is a point on or in it)
    const bool centred = s.initial.kind == InitialKind::ring || s.initial.kind == InitialKind::disk;
    const auto first_state = [&] {
        return centred ? sim::PhasePoint{s.initial.q0, s.initial.v0} : initial_states(s).front();
    };
    if (name == "dt")
        value = dt;
    else if (name == "steps")
        value = steps();
    else if (name == "duration")
        value = steps() * dt;
    else if (name == "every")
        value = static_cast<double>(s.sim.every);
    else if (name == "springs")
        value = spring_count(s);
    else if (name == "m")
        value = m;
    else if (name == "k")
        value = k;
    else if (name == "c")
        value = c;
    else if (name == "m_min")
        value = min_of(s.model.m);
    else if (name == "m_max")
        value = max_of(s.model.m);
    else if (name == "k_min")
        value = min_of(s.model.k);
    else if (name == "k_max")
        value = max_of(s.model.k);
    else if (name == "c_min")
        value = min_of(s.model.c);
    else if (name == "c_max")
        value = max_of(s.model.c);
    else if (name == "zeta")
        value = c / (2 * std::sqrt(k * m));
    else if (name == "omega")
        value = omega;
    else if (name == "omega_dt")
        value = omega * dt;
    else if (name == "period")
        value = 2 * std::numbers::pi / omega;
    else if (name == "periods")
        value = steps() * dt * omega / (2 * std::numbers::pi);
    else if (name == "q0")
        value = first_state().q;
    else if (name == "v0")
        value = first_state().v;
    else if (name == "energy_factor")
        value = 1 + dt * dt * k / m;
    else if (name == "fe_growth") {
        // lambda = (-c + sqrt(c^2 - 4 m k)) / (2 m), the root with the larger |1 + lambda dt|
        const std::complex<double> root = std::sqrt(std::complex<double>(c * c - 4 * m * k, 0));
        const std::complex<double> l1 = (-c + root) / (2 * m), l2 = (-c - root) / (2 * m);
        value = std::max(std::abs(1.0 + l1 * dt), std::abs(1.0 + l2 * dt));
    } else if (name == "fps")
        value = s.animation ? s.animation->fps : 0;
    else
        return force_param_value(s, name, value);
    return true;
}

std::string caption_number(double x) {
    if (std::isfinite(x) && x == std::round(x) && std::abs(x) < 1e15) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.0f", x);
        return buf;
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.4g", x);
    return trim_zeros(buf);
}

namespace {

/// The value of a panel-limit placeholder (x_min, x_max, y_min, y_max), or nullopt when `name`
/// is not one; InvalidInput when it is one but `p` has no such limits.
std::optional<double> limit_value(const std::string& name, const Panel* p, const Scene& s,
                                  const std::string& where) {
    const bool x = name == "x_min" || name == "x_max";
    if (!x && name != "y_min" && name != "y_max") return std::nullopt;
    const std::optional<std::array<double, 2>>* limits =
        p == nullptr ? nullptr : (x ? &p->x_limits : &p->y_limits);
    if (limits == nullptr || !limits->has_value()) {
        throw InvalidInput(
            s.source.string() + ": " + where + ": \"{" + name + "}\" needs the " +
            (p == nullptr ? std::string("a panel's caption and its ") : std::string("panel's ")) +
            (x ? "x_limits" : "y_limits"));
    }
    return (**limits)[name.ends_with("_min") ? 0 : 1];
}

}  // namespace

std::string fill_caption(const std::string& text, const Scene& s, const std::vector<double>& dts,
                         const std::string& where, const Panel* panel_limits) {
    std::string out;
    std::size_t i = 0;
    while (i < text.size()) {
        const std::size_t open = text.find('{', i);
        if (open == std::string::npos) break;
        out.append(text, i, open - i);
        const std::size_t close = text.find('}', open);
        const char before = open > 0 ? text[open - 1] : ' ';
        const bool markup = std::isalpha(static_cast<unsigned char>(before)) || before == '^' ||
                            before == '_' || before == '\\';
        if (close == std::string::npos || markup) {
            out += '{';
            i = open + 1;
            continue;
        }
        const std::string inside = text.substr(open + 1, close - open - 1);
        const std::size_t colon = inside.find(':');
        const std::string name = inside.substr(0, colon);
        double value = 0;
        if (const std::optional<double> limit = limit_value(name, panel_limits, s, where)) {
            value = *limit;
        } else if (!caption_value(s, dts, name, value)) {
            out += '{';
            i = open + 1;
            continue;
        }
        if (colon == std::string::npos) {
            if (name == "dt" && dts.size() > 1) {
                for (std::size_t d = 0; d < dts.size(); ++d)
                    out += (d ? ", " : "") + caption_number(dts[d]);
            } else {
                out += caption_number(value);
            }
        } else {
            const std::string spec = inside.substr(colon + 1);
            if (spec.size() != 3 || spec[0] != '.' ||
                !std::isdigit(static_cast<unsigned char>(spec[1])) ||
                (spec[2] != 'f' && spec[2] != 'g' && spec[2] != 'e')) {
                throw InvalidInput(s.source.string() + ": " + where + ": \"{" + inside +
                                   "}\": expected a format .Nf, .Ng or .Ne (N a digit)");
            }
            const char fmt[] = {'%', '.', spec[1], spec[2], '\0'};
            char buf[64];
            std::snprintf(buf, sizeof buf, fmt, value);
            out += buf;
        }
        i = close + 1;
    }
    if (i < text.size()) out.append(text, i, std::string::npos);
    return out;
}

}  // namespace phasespace::scene

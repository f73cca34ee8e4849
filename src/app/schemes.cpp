#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "analysis/force_analysis.h"
#include "analysis/step_matrix.h"
#include "app/commands.h"
#include "app/force_options.h"
#include "core/error.h"
#include "core/format.h"
#include "core/text.h"
#include "sim/ensemble.h"
#include "sim/registry.h"
#include "sim/run.h"

namespace phasespace::app {
namespace {

struct SchemesOptions {
    double dt = 0.01, m = 1, k = 100, c = 0;
    std::string schemes = "all";
    bool json = false;
    bool explain = false;
    std::string force = "linear";
    std::vector<std::string> params;
    std::string window = "-5:5";
};

/// Force evaluations per step of the general-force stepper ("1+2n": a predictor, then f and
/// its derivatives per Newton iteration; Verlet's second kick is a Newton solve when f depends
/// on v, n = 0 otherwise).
std::string general_evaluations(const sim::ForceMethod& m) {
    using K = sim::ForceMethod::Kind;
    switch (m.kind) {
        case K::runge_kutta:
            return std::to_string(m.stages);
        case K::symplectic_euler:
        case K::symplectic_euler_q:
            return "1";
        case K::velocity_verlet:
            return "2+2n";
        case K::yoshida4:
            return "6+6n";
        case K::backward_euler:
        case K::implicit_midpoint:
            break;
    }
    return "1+2n";
}

/// How the velocity enters a scheme family's step under a general force law.
const char* force_entry(const sim::ForceMethod& m) {
    using K = sim::ForceMethod::Kind;
    switch (m.kind) {
        case K::runge_kutta:
            return "explicit: f(t + c_i dt, q_i, v_i) at every stage";
        case K::symplectic_euler:
            return "explicit kick at the old state: v' = v + dt f(t, q, v)/m, q' = q + dt v'";
        case K::symplectic_euler_q:
            return "drift first, kick with the old v: q' = q + dt v, v' = v + dt f(t + dt, q', "
                   "v)/m";
        case K::velocity_verlet:
            return "first half kick explicit, second implicit in v (Newton): v_h = v + h f(t, q, "
                   "v)/m, q' = q + dt v_h, v' = v_h + h f(t + dt, q', v')/m (h = dt/2; symmetric, "
                   "order 2)";
        case K::yoshida4:
            return "three such Verlet substeps (weights w1, w0, w1; order 4)";
        case K::backward_euler:
            return "implicit: v' = v + dt f(t + dt, q + dt v', v')/m, Newton in v'";
        case K::implicit_midpoint:
            return "implicit: v' = v + dt f(t + dt/2, (q + q')/2, (v + v')/2)/m, Newton in v'";
    }
    return "";
}

/// A small signed quantity for the table: "0" when exactly zero, else 4 significant digits.
std::string small_text(double x) {
    if (x == 0) return "0";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%+.4e", x);
    return buf;
}

std::string optional_text(const std::optional<double>& x) {
    if (!x) return "n/a";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%+.6g", *x);
    return buf;
}

nlohmann::ordered_json json_value(const std::optional<double>& x) {
    if (!x || !std::isfinite(*x)) return nullptr;
    return *x;
}

nlohmann::ordered_json json_value(double x) { return json_value(std::optional<double>(x)); }

/// "[-5, 5]" from --window QMIN:QMAX.
std::pair<double, double> parse_window(const std::string& w) {
    const std::size_t colon = w.find(':');
    const std::string flag = "--window " + one_line(w.substr(0, 60)) + ": ";
    if (colon == std::string::npos) throw InvalidInput(flag + "expected QMIN:QMAX");
    double lo = 0, hi = 0;
    try {
        std::size_t a = 0, b = 0;
        lo = std::stod(w.substr(0, colon), &a);
        hi = std::stod(w.substr(colon + 1), &b);
        if (a != colon || b != w.size() - colon - 1) throw std::invalid_argument("");
    } catch (const std::exception&) {
        throw InvalidInput(flag + "expected two numbers QMIN:QMAX");
    }
    if (!(std::isfinite(lo) && std::isfinite(hi) && lo < hi))
        throw InvalidInput(flag + "expected finite QMIN < QMAX");
    return {lo, hi};
}

/// `schemes` under a general force law: the schemes' facts for it, then at each equilibrium of
/// the first spring in the window every scheme's linearised step.
int run_schemes_force(const SchemesOptions& o, const ForceChoice& force) {
    sim::Ensemble one;
    one.add(0, 0, o.m, o.k, o.c);
    one.force = force.law;
    for (const auto& col : force.columns) one.p.push_back({col.front()});
    sim::validate(one);
    sim::RunParams p;
    p.dt = o.dt;
    sim::validate(p);
    const auto [q_min, q_max] = parse_window(o.window);
    const std::vector<sim::SchemePtr> schemes = sim::parse_scheme_list(o.schemes);
    const bool v_dependent = force.law->depends_on_v();
    auto symplectic = [&](const sim::SchemeInfo& i) -> std::string {
        if (!i.symplectic) return "no";
        return v_dependent ? "not for this force" : "yes";
    };
    const std::vector<analysis::Equilibrium> eqs = analysis::equilibria(one, 0, q_min, q_max);
    auto verdict = [](const analysis::LinearisedStep& s) -> std::string {
        const double r1 = s.spectral_radius - 1;
        if (std::fabs(r1) <= 1e-12) return "closed";
        return r1 > 0 ? "grows" : "decays";
    };
    if (o.json) {
        nlohmann::ordered_json rows = nlohmann::ordered_json::array();
        for (const sim::SchemePtr& s : schemes) {
            const sim::SchemeInfo& i = s->info();
            rows.push_back({{"name", i.name},
                            {"title", i.title},
                            {"order", i.order},
                            {"kind", i.implicit ? "implicit" : "explicit"},
                            {"symplectic", symplectic(i)},
                            {"force_evaluations", general_evaluations(i.method)}});
        }
        nlohmann::ordered_json eq_rows = nlohmann::ordered_json::array();
        for (const analysis::Equilibrium& e : eqs) {
            nlohmann::ordered_json steps = nlohmann::ordered_json::array();
            for (const sim::SchemePtr& s : schemes) {
                const analysis::LinearisedStep l =
                    analysis::linearised_step(*s, o.dt, o.m, e.fq, e.fv);
                steps.push_back({{"name", s->info().name},
                                 {"spectral_radius", json_value(l.spectral_radius)},
                                 {"verdict", verdict(l)}});
            }
            eq_rows.push_back({{"q", e.q},
                               {"kind", analysis::equilibrium_name(e.kind)},
                               {"df_dq", e.fq},
                               {"df_dv", e.fv},
                               {"schemes", steps}});
        }
        const nlohmann::ordered_json j = {{"force", force.law->formula()},
                                          {"m", o.m},
                                          {"k", o.k},
                                          {"c", o.c},
                                          {"dt", o.dt},
                                          {"schemes", rows},
                                          {"equilibria", eq_rows}};
        std::cout << j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace)
                  << "\n"
                  << std::flush;
        return exit_code::ok;
    }
    std::printf("# force f = %s", force.law->formula().c_str());
    for (std::size_t j = 0; j < force.columns.size(); ++j) {
        std::printf("%s %s = %s", j == 0 ? "," : ";", force.law->params()[j].name.c_str(),
                    format_number(force.columns[j].front()).c_str());
    }
    std::printf("; m = %s, k = %s, c = %s, dt = %s\n", format_number(o.m).c_str(),
                format_number(o.k).c_str(), format_number(o.c).c_str(),
                format_number(o.dt).c_str());
    std::printf("%-20s %-26s %5s %-8s %-18s %5s\n", "name", "title", "order", "kind", "symplectic",
                "evals");
    for (const sim::SchemePtr& s : schemes) {
        const sim::SchemeInfo& i = s->info();
        std::printf("%-20s %-26s %5d %-8s %-18s %5s\n", i.name.c_str(), i.title.c_str(), i.order,
                    i.implicit ? "implicit" : "explicit", symplectic(i).c_str(),
                    general_evaluations(i.method).c_str());
    }
    if (force.law->depends_on_t()) {
        std::printf("\n# no equilibria: the force depends on t\n");
        return exit_code::ok;
    }
    std::printf("\n# equilibria (q*, 0) in q = [%s, %s]: %zu\n", format_number(q_min).c_str(),
                format_number(q_max).c_str(), eqs.size());
    for (const analysis::Equilibrium& e : eqs) {
        std::printf("# q* = %.17g: %s (df/dq = %.6g, df/dv = %.6g); the step linearised there:\n",
                    e.q, std::string(analysis::equilibrium_name(e.kind)).c_str(), e.fq + 0.0,
                    e.fv + 0.0);
        for (const sim::SchemePtr& s : schemes) {
            const analysis::LinearisedStep l = analysis::linearised_step(*s, o.dt, o.m, e.fq, e.fv);
            std::printf("  %-20s spectral radius %20.17g  radius - 1 %12s  %s\n",
                        s->info().name.c_str(), l.spectral_radius,
                        small_text(l.spectral_radius - 1).c_str(), verdict(l).c_str());
        }
    }
    if (o.explain) {
        std::printf("\n# how a velocity-dependent force enters each scheme's step\n");
        for (const sim::SchemePtr& s : schemes)
            std::printf("%-20s %s\n", s->info().name.c_str(), force_entry(s->info().method));
    }
    return exit_code::ok;
}

int run_schemes(const SchemesOptions& o) {
    const ForceChoice force = parse_force_options(o.force, o.params);
    if (force.law) return run_schemes_force(o, force);
    sim::Ensemble one;
    one.add(0, 0, o.m, o.k, o.c);
    sim::validate(one);
    sim::RunParams p;
    p.dt = o.dt;
    sim::validate(p);
    const double omega_dt = std::sqrt(o.k / o.m) * o.dt;
    const std::vector<sim::SchemePtr> schemes = sim::parse_scheme_list(o.schemes);
    if (o.json) {
        nlohmann::ordered_json rows = nlohmann::ordered_json::array();
        for (const sim::SchemePtr& s : schemes) {
            const sim::SchemeInfo& i = s->info();
            const analysis::StepAnalysis a = analysis::analyse_step(*s, o.dt, o.m, o.k, o.c);
            rows.push_back({
                {"name", i.name},
                {"title", i.title},
                {"order", i.order},
                {"kind", i.implicit ? "implicit" : "explicit"},
                {"symplectic", i.symplectic},
                {"force_evaluations", i.force_evaluations},
                {"det_minus_one", json_value(a.det_minus_one)},
                {"spectral_radius", json_value(a.spectral_radius)},
                {"radius_minus_one", json_value(a.radius_minus_one)},
                {"period_error", json_value(a.period_error)},
                {"frequency_error", json_value(a.frequency_error)},
                {"verdict", analysis::verdict_name(a.verdict)},
                {"damping", i.damping},
            });
        }
        const nlohmann::ordered_json j = {
            {"m", o.m},       {"k", o.k}, {"c", o.c}, {"dt", o.dt}, {"omega_dt", omega_dt},
            {"schemes", rows}};
        std::cout << j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace)
                  << "\n"
                  << std::flush;
        return exit_code::ok;
    }
    std::printf("# m = %s, k = %s, c = %s, dt = %s (omega dt = %s)\n", format_number(o.m).c_str(),
                format_number(o.k).c_str(), format_number(o.c).c_str(), format_number(o.dt).c_str(),
                format_number(omega_dt).c_str());
    std::printf(
        "# period error = T_num / T_exact - 1 (T_exact the damped period 2 pi / omega_d; n/a when "
        "the exact or the numerical solution does not oscillate); frequency error = omega_num / "
        "omega_d - 1\n");
    std::printf("%-20s %-26s %5s %-8s %-10s %5s %12s %12s %20s %16s %16s  %s\n", "name", "title",
                "order", "kind", "symplectic", "evals", "det M - 1", "radius - 1",
                "spectral radius", "period error", "frequency error", "verdict");
    for (const sim::SchemePtr& s : schemes) {
        const sim::SchemeInfo& i = s->info();
        const analysis::StepAnalysis a = analysis::analyse_step(*s, o.dt, o.m, o.k, o.c);
        std::printf("%-20s %-26s %5d %-8s %-10s %5d %12s %12s %20.17g %16s %16s  %s\n",
                    i.name.c_str(), i.title.c_str(), i.order, i.implicit ? "implicit" : "explicit",
                    i.symplectic ? "yes" : "no", i.force_evaluations,
                    small_text(a.det_minus_one).c_str(), small_text(a.radius_minus_one).c_str(),
                    a.spectral_radius, optional_text(a.period_error).c_str(),
                    optional_text(a.frequency_error).c_str(),
                    std::string(analysis::verdict_name(a.verdict)).c_str());
    }
    if (o.explain) {
        std::printf("\n# how the damping term -c v / m enters each scheme's step\n");
        for (const sim::SchemePtr& s : schemes)
            std::printf("%-20s %s\n", s->info().name.c_str(), s->info().damping.c_str());
    }
    return exit_code::ok;
}

}  // namespace

void add_schemes_command(CLI::App& app, int& status) {
    const auto [cmd, o] = add_command<SchemesOptions>(
        app, status, run_schemes, "schemes",
        "List the schemes: order, explicit/implicit, symplectic, force evaluations, and at the "
        "given spring and dt the step matrix M's det M - 1 and spectral radius - 1 (computed in "
        "extended precision without cancellation), the period error T_num / T_exact - 1 "
        "(T_exact the damped period; n/a when the exact or numerical solution does not "
        "oscillate), the frequency error omega_num / omega_d - 1, and the verdict: spirals "
        "out, spirals in, closed (area preserved exactly, eigenvalues on the unit circle) or "
        "grows linearly (a double eigenvalue -1 or +1 with a Jordan block, e.g. symplectic "
        "Euler at omega dt = 2). Defaults: our default spring and dt (m = 1, k = 100, "
        "dt = 0.01)");
    cmd->add_option("--dt", o->dt, "Time step [s]")->capture_default_str();
    cmd->add_option("--m", o->m, "Mass [kg]")->capture_default_str();
    cmd->add_option("--k", o->k, "Stiffness [N/m]")->capture_default_str();
    cmd->add_option("--c", o->c, "Damping coefficient [N s/m]")->capture_default_str();
    cmd->add_option("--scheme,-s", o->schemes, "Schemes to list: names, 'lecture' or 'all'")
        ->capture_default_str();
    cmd->add_flag("--json", o->json,
                  "Print one JSON object: the spring, dt, omega_dt and per scheme the table's "
                  "fields (null where undefined) and how damping enters its step");
    cmd->add_option("--force", o->force,
                    "Force law: linear (the table above), a preset (duffing, pendulum, "
                    "van-der-pol, morse) or an expression of t, q, v, m, k, c and --param names: "
                    "lists the schemes' facts for it (symplectic: not for this force when it "
                    "depends on v) and, at each equilibrium in --window, every scheme's step "
                    "linearised there (spectral radius, verdict)")
        ->capture_default_str();
    cmd->add_option("--param", o->params,
                    "A force parameter NAME=VALUE (repeatable; the first value of a list)");
    cmd->add_option("--window", o->window, "QMIN:QMAX where equilibria are sought")
        ->capture_default_str();
    cmd->add_flag("--explain", o->explain,
                  "After the table, say how the damping term enters each scheme's step");
}

}  // namespace phasespace::app

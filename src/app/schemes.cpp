#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "analysis/step_matrix.h"
#include "app/commands.h"
#include "core/error.h"
#include "core/format.h"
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
};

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

int run_schemes(const SchemesOptions& o) {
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
    auto o = std::make_shared<SchemesOptions>();
    CLI::App* cmd = app.add_subcommand(
        "schemes",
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
    cmd->add_flag("--explain", o->explain,
                  "After the table, say how the damping term enters each scheme's step");
    cmd->callback([o, &status] { status = run_schemes(*o); });
}

}  // namespace phasespace::app

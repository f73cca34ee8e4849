#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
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
};

int run_schemes(const SchemesOptions& o) {
    sim::Ensemble one;
    one.add(0, 0, o.m, o.k, o.c);
    sim::validate(one);
    sim::RunParams p;
    p.dt = o.dt;
    sim::validate(p);
    std::printf("# m = %s, k = %s, c = %s, dt = %s (omega dt = %s)\n", format_number(o.m).c_str(),
                format_number(o.k).c_str(), format_number(o.c).c_str(), format_number(o.dt).c_str(),
                format_number(std::sqrt(o.k / o.m) * o.dt).c_str());
    std::printf("%-20s %-26s %5s %-8s %-10s %5s %22s %22s %14s  %s\n", "name", "title", "order",
                "kind", "symplectic", "evals", "det M", "spectral radius", "period error",
                "verdict");
    for (const sim::SchemePtr& s : sim::parse_scheme_list(o.schemes)) {
        const sim::SchemeInfo& i = s->info();
        const analysis::StepAnalysis a = analysis::analyse_step(*s, o.dt, o.m, o.k, o.c);
        std::printf("%-20s %-26s %5d %-8s %-10s %5d %22.17g %22.17g %14.6g  %s\n", i.name.c_str(),
                    i.title.c_str(), i.order, i.implicit ? "implicit" : "explicit",
                    i.symplectic ? "yes" : "no", i.force_evaluations, a.determinant,
                    a.spectral_radius, a.period_error,
                    std::string(analysis::verdict_name(a.verdict)).c_str());
    }
    return exit_code::ok;
}

}  // namespace

void add_schemes_command(CLI::App& app, int& status) {
    auto o = std::make_shared<SchemesOptions>();
    CLI::App* cmd = app.add_subcommand(
        "schemes",
        "List the schemes: order, explicit/implicit, symplectic, force evaluations, "
        "and at the given spring and dt the step matrix's determinant, spectral "
        "radius, period error and verdict");
    cmd->add_option("--dt", o->dt, "Time step [s]")->capture_default_str();
    cmd->add_option("--m", o->m, "Mass [kg]")->capture_default_str();
    cmd->add_option("--k", o->k, "Stiffness [N/m]")->capture_default_str();
    cmd->add_option("--c", o->c, "Damping coefficient [N s/m]")->capture_default_str();
    cmd->add_option("--scheme,-s", o->schemes, "Schemes to list: names, 'lecture' or 'all'")
        ->capture_default_str();
    cmd->callback([o, &status] { status = run_schemes(*o); });
}

}  // namespace phasespace::app

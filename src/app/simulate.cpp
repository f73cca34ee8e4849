#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include "analysis/energy.h"
#include "app/commands.h"
#include "app/options.h"
#include "app/simulate.h"
#include "core/error.h"
#include "core/format.h"
#include "io/atomic_file.h"
#include "sim/initial_conditions.h"
#include "sim/run.h"

namespace phasespace::app {
namespace {

/// Appends the CSV rows of one run: spring-major, then by sample.
void write_rows(io::AtomicFile& out, const std::string& scheme, double dt,
                const sim::Ensemble& params, const sim::Trajectory& traj) {
    std::string buf;
    buf.reserve(1 << 16);
    char num[32];
    auto field = [&](double x) {
        buf.append(num, format_number(num, x));
        buf.push_back(',');
    };
    std::string prefix = scheme + ",";
    prefix.append(num, format_number(num, dt));
    prefix.push_back(',');
    for (std::size_t i = 0; i < traj.springs(); ++i) {
        for (std::size_t s = 0; s < traj.samples(); ++s) {
            buf += prefix;
            buf += std::to_string(i);
            buf.push_back(',');
            buf += std::to_string(traj.step(s));
            buf.push_back(',');
            const double q = traj.q(i, s), v = traj.v(i, s);
            field(traj.t(s));
            field(q);
            field(v);
            buf.append(num, format_number(num, analysis::energy(params.m[i], params.k[i], q, v)));
            buf.push_back('\n');
            if (buf.size() > (1 << 16) - 512) {
                out.write(buf);
                buf.clear();
            }
        }
    }
    out.write(buf);
}

/// "--dt 0,nan: ", the start of a message about a flag's value.
std::string flag_text(const char* flag, const std::string& value) {
    return std::string(flag) + " " + value + ": ";
}

void warn_diverged(const std::string& scheme, double dt, const sim::RunResult& r) {
    const std::size_t n = r.diverged();
    if (n == 0) return;
    std::size_t first = 0;
    while (r.nonfinite_step[first] < 0) ++first;
    std::cerr << "phasespace: warning: " << scheme << " at dt = " << format_number(dt) << ": " << n
              << " of " << r.nonfinite_step.size() << " springs became non-finite (spring " << first
              << " at step " << r.nonfinite_step[first]
              << "); their rows show inf/nan from there on\n";
}

}  // namespace

int run_simulate(const SimulateOptions& o) {
    // Validate everything before any work.
    if (o.output != "-") {
        check_output_extension(o.output, {".csv"}, false, "-o", "simulate");
        io::claim_output(o.output, "-o");
    }
    const auto schemes = sim::parse_scheme_list(o.schemes);
    const std::vector<double> dts = sim::parse_parameter_values(o.dt, "--dt");
    sim::RunParams params;
    params.steps = o.steps;
    params.every = o.every;
    params.threads = o.threads;
    params.memory_budget = parse_byte_size(o.memory_budget, "--memory-budget");
    for (double dt : dts) {
        params.dt = dt;
        try {
            sim::validate(params);
        } catch (const InvalidInput& e) {
            throw InvalidInput(flag_text("--dt", o.dt) + e.what());
        }
    }
    const auto states = sim::parse_initial_conditions(o.ensemble, {o.q0, o.v0});
    // "--m 0: mass m = 0 must be finite and > 0"
    const auto values = [&](const char* flag, const std::string& text, const char* name,
                            bool positive) {
        std::vector<double> xs = sim::parse_parameter_values(text, flag);
        for (const double x : xs) {
            if (!std::isfinite(x) || (positive ? !(x > 0) : !(x >= 0))) {
                throw InvalidInput(flag_text(flag, text) + name + " = " + format_number(x) +
                                   " must be finite and " + (positive ? "> 0" : ">= 0"));
            }
        }
        return xs;
    };
    const sim::Ensemble initial = sim::make_ensemble(
        states, values("--m", o.m, "mass m", true), values("--k", o.k, "stiffness k", true),
        values("--c", o.c, "damping c", false), params.memory_budget);
    sim::validate(initial);
    try {
        sim::check_trajectory_budget(initial.size(), params);
    } catch (const sim::InvalidRunParams& e) {
        throw InvalidInput(std::string(e.what()) +
                           "; record every n-th step (--every), or use fewer steps or springs, "
                           "or raise the budget (--memory-budget)");
    }
    const double work = static_cast<double>(initial.size()) * static_cast<double>(params.steps) *
                        static_cast<double>(schemes.size() * dts.size());
    if (work > sim::kMaxSpringSteps) {
        throw InvalidInput("--steps " + std::to_string(params.steps) + ": the runs take " +
                           format_number(work) +
                           " spring-steps (springs x steps x schemes x dt), over the limit of "
                           "1e12; use fewer steps, springs or runs");
    }

    io::AtomicFile out =
        o.output == "-" ? io::AtomicFile::standard_output() : io::AtomicFile(o.output);
    out.write("scheme,dt,spring,step,t,q,v,energy\n");
    sim::Trajectory traj;  // reused across runs
    for (const sim::SchemePtr& scheme : schemes) {
        for (double dt : dts) {
            sim::Ensemble e = initial;
            params.dt = dt;
            const sim::RunResult r = sim::run(*scheme, e, params, &traj);
            write_rows(out, scheme->info().name, dt, initial, traj);
            warn_diverged(scheme->info().name, dt, r);
        }
    }
    out.commit();
    return exit_code::ok;
}

void add_simulate_command(CLI::App& app, int& status) {
    auto o = std::make_shared<SimulateOptions>();
    CLI::App* cmd =
        app.add_subcommand("simulate",
                           "Step springs under one or more schemes and write the samples as CSV "
                           "(scheme,dt,spring,step,t,q,v,energy)");
    cmd->add_option("--scheme,-s", o->schemes,
                    "Scheme name(s), comma-separated, 'lecture' (the notes' five) or 'all'")
        ->capture_default_str();
    cmd->add_option("--dt", o->dt, "Time step(s) [s]: a value, a list a,b,c or lin:A:B:N")
        ->capture_default_str();
    cmd->add_option("--steps,-n", o->steps, "Steps per run")->capture_default_str();
    cmd->add_option("--m", o->m, "Mass(es) [kg]: a value, a list, lin:A:B:N or log:A:B:N")
        ->capture_default_str();
    cmd->add_option("--k", o->k, "Stiffness(es) [N/m], as --m")->capture_default_str();
    cmd->add_option("--c", o->c, "Damping coefficient(s) [N s/m], as --m")->capture_default_str();
    cmd->add_option("--q0", o->q0, "Initial position [m] (centre of ring/disk)")
        ->capture_default_str();
    cmd->add_option("--v0", o->v0, "Initial velocity [m/s] (centre of ring/disk)")
        ->capture_default_str();
    cmd->add_option("--ensemble,-e", o->ensemble,
                    "Initial states: single | ring:N:R[:RV] | disk:N:R[:RV] | "
                    "grid:NQ:NV:QMIN:QMAX:VMIN:VMAX | line:N:QA:VA:QB:VB | "
                    "random:N:SEED:QMIN:QMAX:VMIN:VMAX")
        ->capture_default_str();
    cmd->add_option("--every", o->every, "Record every n-th step (and the last)")
        ->capture_default_str();
    cmd->add_option("--threads,-j", o->threads, "Worker threads (0 = all cores)")
        ->capture_default_str();
    cmd->add_option("--memory-budget", o->memory_budget,
                    "Most memory a trajectory may take (bytes, or with K/M/G suffix)")
        ->capture_default_str();
    cmd->add_option("--output,-o", o->output, "CSV file to write ('-' = standard output)")
        ->capture_default_str();
    cmd->callback([o, &status] { status = run_simulate(*o); });
}

}  // namespace phasespace::app

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "analysis/energy.h"
#include "analysis/force_analysis.h"
#include "app/commands.h"
#include "app/force_options.h"
#include "app/options.h"
#include "app/sample_output.h"
#include "app/simulate.h"
#include "core/error.h"
#include "core/format.h"
#include "core/message.h"
#include "core/stop.h"
#include "core/text.h"
#include "io/atomic_file.h"
#include "sim/initial_conditions.h"
#include "sim/run.h"

namespace phasespace::app {
namespace {

/// One warning per run whose energy column overflowed where q and v did not.
void warn_energy_overflow(const std::string& scheme, double dt, const EnergyOverflow& o) {
    if (o.rows == 0) return;
    std::cerr << "phasespace: warning: " << scheme << " at dt = " << format_number(dt) << ": "
              << o.rows << " rows have energy inf while q and v are finite (spring " << o.spring
              << " at step " << o.step << "): k q^2/2 + m v^2/2 overflows the doubles\n";
}

/// "--dt 0,nan: ", the start of a message about a flag's value.
std::string flag_text(const char* flag, const std::string& value) {
    return std::string(flag) + " " + value + ": ";
}

/// `r` holds the springs from `first_spring` on.
void warn_diverged(const std::string& scheme, double dt, const sim::RunResult& r,
                   std::size_t first_spring) {
    const std::size_t n = r.diverged();
    if (n == 0) return;
    std::size_t first = 0;
    while (r.nonfinite_step[first] < 0) ++first;
    std::cerr << "phasespace: warning: " << scheme << " at dt = " << format_number(dt) << ": " << n
              << " of " << r.nonfinite_step.size() << " springs became non-finite (spring "
              << first_spring + first << " at step " << r.nonfinite_step[first]
              << "); their rows show inf/nan from there on\n";
}

/// The budgets of a `simulate` (scene/cost.h's, given by flags): --memory-budget, then
/// --budget work=N, memory=SIZE, output=SIZE.
struct Budgets {
    std::size_t memory = 0;
    double work = sim::kMaxSpringSteps;
    double output = static_cast<double>(std::size_t{16} << 30);
};

Budgets parse_budgets(const SimulateOptions& o) {
    Budgets b;
    b.memory = parse_byte_size(o.memory_budget, "--memory-budget");
    for (const std::string& entry : o.budgets) {
        const std::size_t eq = entry.find('=');
        const std::string key = entry.substr(0, eq), value = entry.substr(eq + 1);
        const std::string flag = "--budget " + one_line(entry.substr(0, 60)) + ": ";
        if (eq == std::string::npos || value.empty())
            throw InvalidInput(flag + "expected KEY=VALUE with KEY work, memory or output");
        if (key == "work") {
            const std::vector<double> x = sim::parse_parameter_values(value, "--budget work", 1);
            if (x.size() != 1 || !std::isfinite(x[0]) || !(x[0] > 0))
                throw InvalidInput(flag + "expected a positive number of spring-steps");
            b.work = x[0];
        } else if (key == "memory") {
            b.memory = parse_byte_size(value, "--budget memory");
        } else if (key == "output") {
            b.output = static_cast<double>(parse_byte_size(value, "--budget output"));
        } else {
            throw InvalidInput(flag + "unknown budget (known: work, memory, output)");
        }
    }
    return b;
}

/// The most bytes a CSV row takes: the scheme name and seven numbers of at most 24 characters.
constexpr double kCsvRowBytes = 32 + 7 * 25;

/// Springs [begin, end) of `e` with their force law and parameter columns.
sim::Ensemble springs_of(const sim::Ensemble& e, std::size_t begin, std::size_t end) {
    sim::Ensemble out;
    out.reserve(end - begin);
    for (std::size_t i = begin; i < end; ++i) out.add(e.q[i], e.v[i], e.m[i], e.k[i], e.c[i]);
    out.force = e.force;
    for (const std::vector<double>& column : e.p) {
        out.p.emplace_back(column.begin() + static_cast<std::ptrdiff_t>(begin),
                           column.begin() + static_cast<std::ptrdiff_t>(end));
    }
    return out;
}

}  // namespace

int run_simulate(const SimulateOptions& o) {
    // Validate everything before any work.
    const DataFormat format = data_format(o.format, o.output);
    if (o.output != "-") {
        check_output_extension(o.output, {".csv", ".npy", ".h5", ".hdf5"}, false, "-o", "simulate");
        io::claim_output(o.output, "-o");
    }
    if (format == DataFormat::hdf5 && (o.output == "-" || io::is_stream_output(o.output)))
        throw InvalidInput("-o " + one_line(o.output) +
                           ": an HDF5 file needs a file to seek in, not a stream");
    const auto schemes = sim::parse_scheme_list(o.schemes);
    const std::vector<double> dts = sim::parse_parameter_values(o.dt, "--dt");
    sim::RunParams params;
    params.steps = o.steps;
    params.every = o.every;
    params.threads = o.threads;
    const Budgets budgets = parse_budgets(o);
    params.memory_budget = budgets.memory;
    params.newton_tolerance = o.newton_tolerance;
    params.newton_iterations = o.newton_iterations;
    const ForceChoice force = parse_force_options(o.force, o.params);
    for (double dt : dts) {
        params.dt = dt;
        try {
            sim::validate(params);
        } catch (const sim::InvalidRunParams& e) {
            if (e.param == sim::RunParam::newton) {
                throw InvalidInput(std::string("--newton-tolerance/--newton-iterations: ") +
                                   e.what());
            }
            throw InvalidInput(flag_text("--dt", o.dt) + e.what());
        }
    }
    // every state and value is at least one spring: more than the budget holds is refused
    // before the lists are built
    const auto most = static_cast<std::size_t>(static_cast<double>(params.memory_budget) /
                                               sim::ensemble_bytes(1));
    // "--m 0: mass m = 0 must be finite and > 0"
    const auto values = [&](const char* flag, const std::string& text, const char* name,
                            bool positive) {
        std::vector<double> xs = sim::parse_parameter_values(text, flag, most);
        // a general force law takes any finite k (a double well has k < 0)
        if (force.law && std::string_view(flag) == "--k") {
            for (const double x : xs) {
                if (!std::isfinite(x))
                    throw InvalidInput(flag_text(flag, text) + name + " must be finite");
            }
            return xs;
        }
        for (const double x : xs) {
            if (!std::isfinite(x) || (positive ? !(x > 0) : !(x >= 0))) {
                throw InvalidInput(flag_text(flag, text) + name + " = " + format_number(x) +
                                   " must be finite and " + (positive ? "> 0" : ">= 0"));
            }
        }
        return xs;
    };
    const std::vector<double> ms = values("--m", o.m, "mass m", true);
    const std::vector<double> ks = values("--k", o.k, "stiffness k", true);
    const std::vector<double> cs = values("--c", o.c, "damping c", false);
    // a ring's or disk's velocity radius defaults to R sqrt(k/m) of the first spring, as in a
    // scene's [initial] table
    core::name_request("the initial states of --ensemble " + o.ensemble);
    const auto states =
        sim::parse_initial_conditions(o.ensemble, {o.q0, o.v0}, ms.front(), ks.front(), most);
    const std::size_t springs = std::max({states.size(), ms.size(), ks.size(), cs.size()});
    core::name_request("an ensemble of " + std::to_string(springs) + " springs (about " +
                       format_bytes(sim::ensemble_bytes(static_cast<double>(springs))) +
                       ") from --ensemble " + o.ensemble);
    const sim::Ensemble whole =
        sim::make_ensemble(states, ms, ks, cs, force.law, force.columns, params.memory_budget);
    sim::validate(whole);
    sim::check_initial_force(whole);
    // the springs of this run (a shard's slice: each spring has the values of the whole run)
    const SpringSlice slice = parse_spring_slice(o.springs, whole.size());
    const sim::Ensemble initial = springs_of(whole, slice.begin, slice.end);
    // the runs are stepped and written a block of springs at a time
    const std::size_t samples =
        static_cast<std::size_t>(sim::Trajectory::sample_count(params.steps, params.every));
    const std::size_t block = std::min(sample_block_springs(samples), initial.size());
    try {
        sim::check_trajectory_budget(block, params);
    } catch (const sim::InvalidRunParams& e) {
        throw InvalidInput(std::string(e.what()) +
                           "; record every n-th step (--every), or use fewer steps or springs, "
                           "or raise the budget (--memory-budget)");
    }
    core::name_request("the runs of " + std::to_string(initial.size()) + " springs, " +
                       std::to_string(block) + " at a time with " + std::to_string(samples) +
                       " samples each");
    const double work = static_cast<double>(initial.size()) * static_cast<double>(params.steps) *
                        static_cast<double>(schemes.size() * dts.size());
    if (work > budgets.work) {
        throw InvalidInput("--steps " + std::to_string(params.steps) + ": the runs take " +
                           format_number(work) +
                           " spring-steps (springs x steps x schemes x dt), over the work budget "
                           "of " +
                           format_number(budgets.work) +
                           "; use fewer steps, springs or runs, or raise the budget (--budget "
                           "work=N)");
    }
    const double rows =
        static_cast<double>(initial.size()) *
        static_cast<double>(sim::Trajectory::sample_count(params.steps, params.every)) *
        static_cast<double>(schemes.size() * dts.size());
    if (rows * kCsvRowBytes > budgets.output) {
        throw InvalidInput("--steps " + std::to_string(params.steps) + ": the CSV of " +
                           format_count(rows) + " rows may take up to " +
                           format_bytes(rows * kCsvRowBytes) + ", over the output budget of " +
                           format_bytes(budgets.output) +
                           "; record every n-th step (--every), use fewer steps, springs or "
                           "runs, or raise the budget (--budget output=SIZE)");
    }

    SampleFileSpec spec;
    for (const sim::SchemePtr& scheme : schemes) {
        for (double dt : dts) {
            spec.layout.schemes.push_back(scheme->info().name);
            spec.layout.dt.push_back(dt);
        }
    }
    spec.layout.steps = params.steps;
    spec.layout.every = params.every;
    spec.layout.sample_steps = sim::Trajectory::sample_steps(params.steps, params.every);
    spec.layout.springs = initial.size();
    spec.first_spring = slice.begin;
    spec.header = slice.begin == 0 && !o.no_header;
    // SIGINT/SIGTERM: a run stops within 256 steps; the uncommitted file is discarded
    const core::StopSignals stop;
    params.stop = stop.token();
    const std::unique_ptr<SampleSink> sink = make_sample_sink(format, o.output, spec, initial);
    const std::string stopped = "the samples were not all written (a file output is not left)";
    sim::Trajectory traj;  // reused across blocks and runs
    for (std::size_t run = 0; run < spec.layout.runs(); ++run) {
        const sim::Scheme& scheme = *schemes[run / dts.size()];
        params.dt = spec.layout.dt[run];
        sim::RunResult result;
        EnergyOverflow overflow;
        for (std::size_t first = 0; first < initial.size(); first += block) {
            sim::Ensemble e = springs_of(initial, first, std::min(first + block, initial.size()));
            const sim::RunResult r = sim::run(scheme, e, params, &traj);
            stop.check(stopped);
            result.nonfinite_step.insert(result.nonfinite_step.end(), r.nonfinite_step.begin(),
                                         r.nonfinite_step.end());
            sink->write_block(run, first, e, traj, overflow);
        }
        warn_diverged(spec.layout.schemes[run], params.dt, result, slice.begin);
        warn_energy_overflow(spec.layout.schemes[run], params.dt, overflow);
    }
    sink->commit();
    return exit_code::ok;
}

void add_simulate_command(CLI::App& app, int& status) {
    const auto [cmd, o] = add_command<SimulateOptions>(
        app, status, run_simulate, "simulate",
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
                    "random:N:SEED:QMIN:QMAX:VMIN:VMAX; ring and disk: radius R along q and RV "
                    "along v around (q0, v0), RV = R sqrt(k/m) of the first --m and --k "
                    "when not given (as a scene's [initial] radius_v)")
        ->capture_default_str();
    cmd->add_option("--every", o->every, "Record every n-th step (and the last)")
        ->capture_default_str();
    cmd->add_option("--threads,-j", o->threads, "Worker threads (0 = all cores)")
        ->capture_default_str();
    cmd->add_option("--memory-budget", o->memory_budget,
                    "Most memory a trajectory may take (bytes, or with K/M/G suffix)")
        ->capture_default_str();
    cmd->add_option("--budget", o->budgets,
                    "A budget checked before any work: work=N (spring-steps, default 1e12), "
                    "memory=SIZE (as --memory-budget), output=SIZE (CSV bytes, default 16G); "
                    "repeatable");
    cmd->add_option("--output,-o", o->output,
                    "File to write ('-' = standard output): .csv, .npy or .h5/.hdf5")
        ->capture_default_str();
    cmd->add_option("--format,-f", o->format,
                    "csv (default), npy (a structured array, one record per CSV row) or hdf5 "
                    "(datasets q, v, energy [run][spring][sample]); default: by -o's extension");
    cmd->add_option("--springs", o->springs,
                    "A shard: springs A to B - 1 of the ensemble (0-based; A: and :B run to the "
                    "ends), with the values they have in the whole run; a CSV from A > 0 has no "
                    "header, so that the shards of one run concatenate to the whole; "
                    "`phasespace merge` joins any shards");
    cmd->add_flag("--no-header", o->no_header, "CSV: no header line");
    cmd->add_option("--force", o->force,
                    "Force law m q'' = f(t, q, v): linear, duffing, pendulum, van-der-pol, morse, "
                    "or an expression of t, q, v, m, k, c and --param names, e.g. "
                    "'-k*q - c*v - beta*q^3 + F0*cos(Omega*t)'; the energy column is empty for "
                    "a law that depends on v or t")
        ->capture_default_str();
    cmd->add_option("--param", o->params,
                    "A force parameter NAME=VALUES (values as --k; repeatable): duffing beta, "
                    "pendulum g and L, van-der-pol mu, morse D and a; F0 and Omega on a preset "
                    "add the drive F0 cos(Omega t)");
    cmd->add_option("--newton-tolerance", o->newton_tolerance,
                    "Implicit schemes under a general force: Newton stops at |r| <= "
                    "tol max(1, |v|, |v'|, |dt f/m|), r = v' - v - dt f/m [m/s]")
        ->capture_default_str();
    cmd->add_option("--newton-iterations", o->newton_iterations,
                    "Implicit schemes under a general force: Newton iterations per step before "
                    "the run fails with exit code 1")
        ->capture_default_str();
}

}  // namespace phasespace::app

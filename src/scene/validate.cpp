// The whole scene: what sim would reject, checked before anything runs.

#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "core/format.h"
#include "core/names.h"
#include "scene/cost.h"
#include "scene/parse_impl.h"
#include "sim/ensemble.h"
#include "sim/run.h"
#include "sim/trajectory.h"

namespace phasespace::scene::detail {
namespace {

/// The sim table's key each sim::RunParam is given by (steps: duration when that is set).
constexpr auto kRunParamKeys = name_table<sim::RunParam>({
    {sim::RunParam::dt, "dt"},
    {sim::RunParam::steps, "steps"},
    {sim::RunParam::every, "every"},
    {sim::RunParam::threads, "threads"},
    {sim::RunParam::memory_budget, "memory_budget"},
});

std::string_view run_param_key(sim::RunParam param, bool has_duration) {
    if (param == sim::RunParam::steps && has_duration) return "duration";
    return kRunParamKeys.name_of(param);
}

}  // namespace

void validate_runs(const Reader& r, const Table& sim_table, const Table& initial_table,
                   const std::vector<Table>& panel_tables, const Scene& scene) {
    const double springs = state_count(scene.initial) * scene.model.combinations();
    const double budget = static_cast<double>(scene.sim.memory_budget);
    if (sim::ensemble_bytes(springs) > budget) {
        r.fail(initial_table, "an ensemble of " + format_count(springs) +
                                  " springs (initial states x m x k x c) needs " +
                                  format_bytes(sim::ensemble_bytes(springs)) +
                                  ", over the memory budget of " + format_bytes(budget) +
                                  "; use fewer initial states or parameter values, or raise "
                                  "sim.memory_budget");
    }
    double total = 0;
    // a scene of density panels only records no trajectory (figure/density_stream.h)
    const bool records = !streams_density(scene);
    for (const double dt : scene.sim.dt) {
        const sim::RunParams p = run_params(scene, dt);
        try {
            sim::validate(p);
        } catch (const sim::InvalidRunParams& e) {
            const std::string_view key = run_param_key(e.param, scene.sim.duration.has_value());
            if (sim_table.get(key)) r.fail(*sim_table.get(key), sim_table.key(key), e.what());
            r.fail(sim_table, e.what());
        }
        try {
            if (records) sim::check_trajectory_budget(static_cast<std::size_t>(springs), p);
        } catch (const sim::InvalidRunParams& e) {
            r.fail(sim_table, std::string(e.what()) +
                                  "; record every n-th step (sim.every), or use fewer steps or "
                                  "springs, or raise the budget (sim.memory_budget) (at dt = " +
                                  format_number(dt) + ")");
        }
        const double samples = static_cast<double>(sim::Trajectory::sample_count(p.steps, p.every));
        if (records)
            total += static_cast<double>(scene.sim.schemes.size()) *
                     sim::Trajectory::bytes(springs, samples);
    }
    // The cost model (scene/cost.h) of a still render; animate checks its frames' itself. The
    // work first (a run too long is that, before its trajectories are too large), the rest
    // after the trajectories' own checks above.
    const Cost cost = estimate_cost(scene, Request::still);
    const auto check = [&](const Cost& c) {
        try {
            check_cost(scene, c);
        } catch (const InvalidInput& e) {
            // the runs alone over the work budget: at the key that sets their length
            const char* key = scene.sim.duration ? "duration" : "steps";
            const toml::node* n = sim_table.get(key);
            if (c.run_steps > scene.sim.work_budget && n) r.fail(*n, sim_table.key(key), e.what());
            // the runs within it, a convergence sweep not: at the heaviest sweep's range
            const auto panel = static_cast<std::size_t>(c.heaviest_convergence);
            if (c.run_steps + c.energy_steps <= scene.sim.work_budget &&
                c.heaviest_convergence >= 0 && panel < panel_tables.size()) {
                const Table& t = panel_tables[panel];
                if (const toml::node* dt = t.get("convergence_dt"))
                    r.fail(*dt, t.key("convergence_dt"), e.what());
                r.fail(t, e.what());
            }
            r.fail(sim_table, e.what());
        }
    };
    Cost work = cost;
    work.memory_bytes = work.output_bytes = 0;
    check(work);
    if (total > budget) {
        const std::size_t runs = scene.sim.schemes.size() * scene.sim.dt.size();
        r.fail(sim_table,
               "the " + std::to_string(runs) + " runs (schemes x dt) need " + format_bytes(total) +
                   " for their trajectories, over the memory budget of " + format_bytes(budget) +
                   "; record every n-th step (sim.every), use fewer runs, steps or "
                   "springs, or raise sim.memory_budget");
    }
    check(cost);
    // The states at the first m, k, c: every state checked by sim itself (the m, k and c lists
    // were checked value by value above), a block of springs at a time, so that a scene of
    // 10^7 springs is not built whole here only to be checked (and built again by its runs)
    try {
        const std::vector<sim::PhasePoint> states = initial_states(scene);
        const sim::ForcePtr law = scene.model.force_law();
        std::vector<std::vector<double>> first_params;
        if (law) {
            for (const sim::ForceParam& p : law->params())
                first_params.push_back({scene.model.param_values(p).front()});
        }
        constexpr std::size_t block = 1 << 14;
        std::vector<sim::PhasePoint> part;
        for (std::size_t first = 0; first < states.size() || first == 0; first += block) {
            const std::size_t end = std::min(states.size(), first + block);
            part.assign(states.begin() + static_cast<std::ptrdiff_t>(first),
                        states.begin() + static_cast<std::ptrdiff_t>(end));
            const sim::Ensemble e = sim::make_ensemble(
                part, {scene.model.m.front()}, {scene.model.k.front()}, {scene.model.c.front()},
                law, first_params, scene.sim.memory_budget);
            sim::validate(e, first);
            sim::check_initial_force(e, first);
        }
    } catch (const InvalidInput& e) {
        r.fail(initial_table, e.what());
    }
}

}  // namespace phasespace::scene::detail

#include "figure/runs.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>
#include <utility>

#include "core/error.h"
#include "sim/registry.h"

namespace phasespace::figure {

std::vector<SceneRun> scene_runs(const scene::Scene& s) {
    std::vector<SceneRun> out;
    for (const auto& name : s.sim.schemes)
        for (double dt : s.sim.dt)
            out.push_back({{sim::find_scheme(name), dt}, scene::run_params(s, dt)});
    return out;
}

sim::Ensemble scene_ensemble(const scene::Scene& s, std::size_t first, std::size_t end_spring) {
    sim::Ensemble initial = scene::make_ensemble(s);
    const std::size_t end = std::min(end_spring, initial.size());
    if (first == 0 && end == initial.size()) return initial;
    if (first >= end)
        throw InvalidInput("springs " + std::to_string(first) + ":" + std::to_string(end) +
                           " hold no spring of the " + std::to_string(initial.size()));
    sim::Ensemble part;
    part.reserve(end - first);
    for (std::size_t i = first; i < end; ++i)
        part.add(initial.q[i], initial.v[i], initial.m[i], initial.k[i], initial.c[i]);
    part.force = initial.force;
    for (const std::vector<double>& column : initial.p)
        part.p.emplace_back(column.begin() + static_cast<std::ptrdiff_t>(first),
                            column.begin() + static_cast<std::ptrdiff_t>(end));
    return part;
}

void simulate_scene(const scene::Scene& s, std::vector<sim::BatchRun>& runs,
                    const SimulateOptions& options) {
    const sim::Ensemble initial = scene_ensemble(s, options.first_spring, options.end_spring);
    std::vector<sim::BatchRun> out;
    std::size_t reuse = 0;
    for (SceneRun& run : scene_runs(s)) {
        if (options.every_step) run.params.every = 1;
        run.params.stop = options.stop;
        sim::BatchRun r = reuse < runs.size() ? std::move(runs[reuse++]) : sim::BatchRun{};
        r.spec = std::move(run.spec);
        r.final_state = initial;
        r.first_kept = 0;
        r.last_step = 0;
        r.dropped_max_abs_q.clear();
        r.result = sim::run(*r.spec.scheme, r.final_state, run.params, &r.trajectory);
        out.push_back(std::move(r));
    }
    runs = std::move(out);
}

std::vector<sim::BatchRun> simulate_scene(const scene::Scene& s, bool every_step,
                                          core::StopToken stop) {
    std::vector<sim::BatchRun> runs;
    simulate_scene(s, runs, {.every_step = every_step, .stop = stop});
    return runs;
}

std::vector<sim::BatchRun> runs_until(const scene::Scene& s,
                                      const std::vector<sim::BatchRun>& every_step, double t) {
    std::vector<sim::BatchRun> out;
    out.reserve(every_step.size());
    for (const sim::BatchRun& full : every_step) {
        const sim::Trajectory& src = full.trajectory;
        assert(src.every() == 1);
        const std::int64_t last = src.step(src.samples() - 1);
        const std::int64_t steps =
            std::clamp<std::int64_t>(std::llround(t / full.spec.dt), 0, last);
        sim::BatchRun r;
        r.spec = full.spec;
        r.trajectory.reset(src.springs(), steps, s.sim.every, full.spec.dt);
        for (std::size_t smp = 0; smp < r.trajectory.samples(); ++smp) {
            const auto row = static_cast<std::size_t>(r.trajectory.step(smp));
            std::copy_n(src.q_row(row), src.stride(), r.trajectory.q_row(smp));
            std::copy_n(src.v_row(row), src.stride(), r.trajectory.v_row(smp));
        }
        r.cut_time = t;
        r.final_state = full.final_state;
        const std::size_t end = r.trajectory.samples() - 1;
        for (std::size_t i = 0; i < r.final_state.size(); ++i) {
            r.final_state.q[i] = r.trajectory.q(i, end);
            r.final_state.v[i] = r.trajectory.v(i, end);
        }
        r.result = full.result;
        for (std::int64_t& st : r.result.nonfinite_step)
            if (st > steps) st = -1;
        out.push_back(std::move(r));
    }
    return out;
}

}  // namespace phasespace::figure

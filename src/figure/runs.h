#pragma once
// A scene's runs: every scheme of sim.schemes at every sim.dt on the scene's ensemble. The one
// place that expands a scene into runs, for render, animate, golden and interactive sessions.

#include <csignal>
#include <vector>

#include "core/stop.h"
#include "scene/scene.h"
#include "sim/run.h"

namespace phasespace::figure {

/// One run of a scene: its scheme and time step, and the parameters it runs under.
struct SceneRun {
    sim::RunSpec spec;
    sim::RunParams params;  ///< scene::run_params of the scene at spec.dt
};

/// The runs of a scene in order: each scheme of sim.schemes (outer) at each sim.dt (inner).
/// Throws InvalidInput for a scheme the registry does not know.
std::vector<SceneRun> scene_runs(const scene::Scene& scene);

/// Springs [first, end) of scene::make_ensemble(scene), each with the values it has in the
/// whole ensemble (end clamped to its size; all of it by default). Throws InvalidInput when the
/// slice holds no spring.
sim::Ensemble scene_ensemble(const scene::Scene& scene, std::size_t first = 0,
                             std::size_t end = static_cast<std::size_t>(-1));

/// How simulate_scene records and stops.
struct SimulateOptions {
    /// record every step (for runs_until), not every sim.every steps
    bool every_step = false;
    /// once it asks to stop, the runs end early (see sim::RunParams::stop) and are garbage
    core::StopToken stop;
    /// only springs [first_spring, end_spring) of the scene's ensemble (a shard: each spring
    /// with the values it has in the whole run); end_spring is clamped to the ensemble
    std::size_t first_spring = 0;
    std::size_t end_spring = static_cast<std::size_t>(-1);
};

/// Simulates the runs of `scene` (scene_runs, from scene::make_ensemble) into `runs`, whose
/// trajectories' buffers are reused where they are large enough; runs beyond the scene's are
/// dropped.
void simulate_scene(const scene::Scene& scene, std::vector<sim::BatchRun>& runs,
                    const SimulateOptions& options = {});

/// The runs of `scene`, as the overload above simulates them into an empty list.
std::vector<sim::BatchRun> simulate_scene(const scene::Scene& scene, bool every_step = false,
                                          core::StopToken stop = {});

/// Copies of `every_step` (runs recorded at every step) cut at simulated time `t` [s]: a run at
/// time step dt keeps its first round(t / dt) steps (at most all), recorded every sim.every
/// steps and at the last, as if the scene had been run with sim.duration = t.
std::vector<sim::BatchRun> runs_until(const scene::Scene& scene,
                                      const std::vector<sim::BatchRun>& every_step, double t);

}  // namespace phasespace::figure

#pragma once
// The one cost model of a request: what a validated scene asks of the machine (spring-steps,
// samples kept, memory, pixels, frames, bytes written), computed from the scene alone before
// anything is allocated or stepped, and the budgets it is checked against (sim.work_budget,
// sim.memory_budget, sim.output_budget; `--budget KEY=VALUE` on the commands sets them). The
// scene parser checks a still render's cost; animate checks its frames' (check_cost). The
// estimate is an upper bound of the work within kWorkFactor (tests/scene/cost_test.cpp counts
// the real spring-steps with sim::spring_steps_taken()).

#include <cstdint>
#include <string>

#include "scene/scene.h"

namespace phasespace::scene {

/// What the request writes.
enum class Request {
    still,   ///< one PNG (render, golden, interactive)
    gif,     ///< animate: one GIF of every frame
    video,   ///< animate: MP4 or WebM through ffmpeg
    frames,  ///< animate: one PNG per frame
};

/// The most spring-steps the estimate may exceed the real count by (and the real count the
/// estimate): the estimate counts every run to its end, the real count skips nothing but the
/// steps of a run stopped early and adds the replays of overflowing intervals (at most 256
/// steps per 64-spring tile per overflow interval).
inline constexpr double kWorkFactor = 2;

struct Cost {
    double run_steps = 0;             ///< spring-steps of the runs (springs x steps x schemes x dt)
    double convergence_steps = 0;     ///< spring-steps of the convergence panels' error sweeps
    double energy_steps = 0;          ///< spring-steps of an animation's energy pre-pass
    double samples = 0;               ///< samples kept: springs x samples summed over the runs
    double panels = 0;                ///< panels drawn (after repeat)
    double drawn_points = 0;          ///< orbit points drawn, over all panels
    double largest_panel_points = 0;  ///< orbit points of the panel that draws the most
    double pixels = 0;                ///< output pixels of one image
    std::int64_t frames = 1;          ///< images drawn
    int heaviest_convergence = -1;    ///< the scene panel whose error sweep takes the most steps
    double memory_bytes = 0;          ///< estimated peak memory beyond the process's base
    double output_bytes = 0;          ///< at most this many bytes are written

    double spring_steps() const { return run_steps + convergence_steps + energy_steps; }
};

/// The frames `phasespace animate` draws of `scene` (its [animation] table, or the defaults):
/// animation.frames, else round(duration x fps), else the run's end at time_scale and fps.
std::int64_t animation_frames(const Scene& scene);

/// The cost of `request` on `scene`.
Cost estimate_cost(const Scene& scene, Request request);

/// Throws InvalidInput, one line, when `cost` is over one of the scene's budgets: what was
/// asked, the budget, and what to change ("...; raise it with --budget work=N or
/// sim.work_budget"). `where` prefixes the message (a scene's file, or empty).
void check_cost(const Scene& scene, const Cost& cost, const std::string& where = "");

/// estimate_cost and check_cost in one.
void check_cost(const Scene& scene, Request request);

/// The `--budget KEY=VALUE` flags as `--set` overrides: work=N (spring-steps), memory=SIZE,
/// output=SIZE -> sim.work_budget, sim.memory_budget, sim.output_budget. Throws InvalidInput
/// naming the flag for another key or a malformed entry.
std::string budget_override(const std::string& flag_value);

}  // namespace phasespace::scene

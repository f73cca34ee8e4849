#pragma once
// The stepping loop: a scheme, a time step and a number of steps applied to an ensemble,
// multi-threaded across springs, optionally recording a trajectory.

#include <csignal>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/stop.h"
#include "sim/ensemble.h"
#include "sim/registry.h"
#include "sim/trajectory.h"

namespace phasespace::sim {

struct RunParams {
    double dt = 0.01;           ///< time step [s], finite and > 0
    std::int64_t steps = 1000;  ///< steps to take, >= 0
    std::int64_t every = 1;     ///< record every `every`-th step (and the last), >= 1
    int threads = 0;            ///< worker threads, 0 = one per core
    std::size_t memory_budget = kDefaultMemoryBudget;  ///< bytes a trajectory may take
    /// once it asks to stop, the run stops within 256 steps; the ensemble, trajectory and
    /// result are then incomplete and only fit for discarding
    core::StopToken stop;
    /// a general force law's implicit schemes: Newton stops at |residual| <= tol times the
    /// largest of 1, |v|, |v'| and |dt f / m| [m/s] (sim/force_step.h)
    double newton_tolerance = 1e-12;
    int newton_iterations = 50;  ///< and fails (NumericalFailure, exit 1) after this many
    /// steps taken before this run (a resumed piece): a general force law's time starts at
    /// first_step dt; recorded rows still count from this run's start
    std::int64_t first_step = 0;
};

/// The most spring-steps (springs x steps, summed over runs) a scene or `simulate` may ask
/// for: about 15 minutes at 1 G spring-steps/s. More is a mistake rejected before any work.
inline constexpr double kMaxSpringSteps = 1e12;

/// What happened to each spring.
struct RunResult {
    /// Per spring: the first step after which q or v was not finite, or -1.
    std::vector<std::int64_t> nonfinite_step;
    /// Number of springs that became non-finite.
    std::size_t diverged() const;
};

/// The RunParams field an InvalidRunParams is about.
enum class RunParam { dt, steps, every, threads, memory_budget, newton };

/// A RunParams value sim refuses. The message speaks of the quantity ("time step dt = 0 must
/// be finite and > 0"), not of how it was given: a caller that knows (a flag, a scene key)
/// names that, from `param`.
class InvalidRunParams : public InvalidInput {
  public:
    InvalidRunParams(RunParam which, const std::string& message)
        : InvalidInput(message), param(which) {}
    RunParam param;
};

/// Throws InvalidRunParams for dt not finite and > 0, steps < 0, every < 1, threads < 0.
void validate(const RunParams& params);

/// Throws InvalidRunParams (RunParam::memory_budget; saying how many samples were asked and
/// what they need) when recording `springs` springs under `params` would exceed the memory
/// budget. Callers add the remedy in their own terms (recording stride, budget).
void check_trajectory_budget(std::size_t springs, const RunParams& params);

/// Throws InvalidInput naming the first spring whose force is not finite at its initial state
/// (a general force law only; t = 0), as spring first_spring + i for its spring i.
void check_initial_force(const Ensemble& ensemble, std::size_t first_spring = 0);

/// Steps every spring of `ensemble` in place by params.steps steps of `scheme`. When
/// `trajectory` is not null it is reset (buffers reused) and receives the samples. Springs
/// that overflow are flagged and left non-finite; the others are unaffected. Results are
/// bit-identical for any thread count. Validates everything before any work. Under a general
/// force law (Ensemble::force) every scheme steps through sim/force_step.h; a Newton failure
/// of an implicit scheme throws NumericalFailure naming the spring, step and residual.
RunResult run(const Scheme& scheme, Ensemble& ensemble, const RunParams& params,
              Trajectory* trajectory = nullptr);

/// run() continued from a state an earlier run() of the same springs reached (a run stepped
/// in pieces, as sim::WindowedRecording does): springs that overflowed before hold non-finite
/// q or v and are stepped on as run() steps them (they stay non-finite; their nonfinite_step
/// here is 1), where run() would refuse the ensemble. m, k and c are validated as by run().
RunResult resume(const Scheme& scheme, Ensemble& ensemble, const RunParams& params,
                 Trajectory* trajectory = nullptr);

/// Spring-steps the scheme kernels have taken in this process (springs x steps of every
/// run(), resume() and their replays of an overflowing interval): the count the cost model's
/// estimate (scene/cost.h) is tested against. Relaxed atomic; cheap (once per tile interval).
std::uint64_t spring_steps_taken();

/// One run of a batch: a scheme at a time step.
struct RunSpec {
    SchemePtr scheme;
    double dt = 0.01;
};

/// The outcome of one run of a batch.
struct BatchRun {
    RunSpec spec;
    Ensemble final_state;
    Trajectory trajectory;
    RunResult result;
    /// The window of a sim::WindowedRecording (sim/recording.h), which may hold only the samples
    /// its caller still reads; the layout of a windowed trajectory is documented there.
    /// first_kept = 0 (every run but a windowed one): the trajectory holds every sample.
    std::size_t first_kept = 0;             ///< first sample held after sample 0, or 0
    std::int64_t last_step = 0;             ///< step of the last sample, when first_kept > 0
    std::vector<double> dropped_max_abs_q;  ///< per spring: largest finite |q| not held
    /// The simulated time a cut of a run was asked for (WindowedRecording::until, the
    /// figure's runs_until: an animation frame's exact time, which the last sample at
    /// round(t / dt) steps may miss by up to dt / 2); -1 for a whole run.
    double cut_time = -1;
    /// A run stepped without a trajectory (figure/density_stream.h): its samples are these
    /// initial states (sample 0) and, once last_step > 0, final_state at step last_step; the
    /// trajectory is empty. Null for every other run.
    std::shared_ptr<const Ensemble> initial;
};

/// Runs every spec on a copy of `initial` (schemes x dt values), recording trajectories.
/// The combined memory of all trajectories is checked against params.memory_budget first.
std::vector<BatchRun> run_batch(const std::vector<RunSpec>& specs, const Ensemble& initial,
                                const RunParams& params);

}  // namespace phasespace::sim

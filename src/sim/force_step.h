#pragma once
// The general-force stepper: every scheme's family (sim::ForceMethod) on a = f(t, q, v) / m,
// over a block of springs with their parameter columns. Explicit RK stages are evaluated at
// t + c_i dt; backward Euler and implicit midpoint solve for the new velocity by Newton's
// method with the law's df/dq and df/dv. Each lane goes through the same operations whatever
// the block, so results do not depend on the thread count.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/stop.h"
#include "sim/force.h"
#include "sim/scheme.h"

namespace phasespace::sim {

/// One block's stepping request.
struct ForceStepParams {
    double dt = 0.01;             ///< time step [s]
    std::int64_t first_step = 0;  ///< steps taken before (t = first_step dt at the start)
    std::int64_t steps = 0;       ///< steps to take
    /// Newton stops at |r| <= tol max(1, |v'|, |v|, |dt f / m|), r = v' - v - dt f / m [m/s]
    double newton_tolerance = 1e-12;
    int newton_iterations = 50;  ///< Newton iterations at most per step
    /// f depends on v (the law's v-dependence or a damping c != 0 in the block): Verlet's
    /// second half kick is then solved by Newton too
    bool v_dependent = true;
};

/// Where Newton failed: the first failing lane of a block (lowest step, then lane).
struct NewtonFailureAt {
    std::size_t lane = 0;
    std::int64_t step = 0;  ///< 1-based index of the step that failed
    double residual = 0;    ///< |residual| after the last iteration [m/s]
    int iterations = 0;
};

/// Steps n <= kForceBlock springs (q, v in place; m their masses; `columns` their parameters,
/// already bound to `eval`) by params.steps steps of `method`. Records into `rec` as the tile
/// kernels do (rows after every `every`-th global step). nonfinite_step[i] (-1 = finite so
/// far) receives the first step after which lane i's q or v was not finite. Stops early when
/// `stop` asks. Returns the first Newton failure, after which the block is not stepped on.
/// `trace`, when set, receives lane 0's |residual| at each Newton iteration of the first step.
std::optional<NewtonFailureAt> advance_force_block(
    const ForceMethod& method, ForceEvaluator& eval, const double* m, std::size_t n, double* q,
    double* v, const ForceStepParams& params, const TileRecorder* rec, std::int64_t* nonfinite_step,
    const core::StopToken* stop = nullptr, std::vector<double>* trace = nullptr);

}  // namespace phasespace::sim

#pragma once
// States stepped and looked at in one pass: a tile of springs is loaded, stepped by `every`
// steps, handed to a visitor while it is still in cache, stepped on, and stored back once. No
// trajectory is kept: what the visitor makes of the states (a density's counts) is all the
// memory beyond the ensemble. The density panels and their benchmark step through it.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "core/stop.h"
#include "sim/ensemble.h"
#include "sim/registry.h"

namespace phasespace::sim {

/// Sees the states of springs [first, first + count) after a visit's steps: q and v hold
/// `count` positions [m] and velocities [m/s]. `worker` (< TileStepper::workers()) is the
/// calling thread's index: calls with different workers may run at once, calls with one
/// worker never do.
using TileVisitor = std::function<void(std::size_t worker, std::size_t first, const double* q,
                                       const double* v, std::size_t count)>;

/// As TileVisitor, after the step `at[visit]` of a TileStepper::step_visiting call.
using StepVisitor = std::function<void(std::size_t worker, std::size_t visit, std::size_t first,
                                       const double* q, const double* v, std::size_t count)>;

/// Steps an ensemble under the linear law in place, tile by tile, visiting the states.
/// The springs' parameters (m, k, c) are read once, at construction: they must not change
/// afterwards (q and v may). A spring that overflows is stepped on non-finite (no step is
/// recorded for it unless step_visiting is given `nonfinite`). States are bit-identical to
/// sim::run's for the same steps, whatever the thread count. A stop request is seen between
/// tiles: a call then steps no further tile (a 10^7-spring step stops within a tile's time).
class TileStepper {
  public:
    /// Throws InvalidInput for an ensemble sim::validate_parameters refuses or one under a
    /// general force law. `threads` 0 = one per core. Once `stop` asks to stop, step() and
    /// step_visiting() step and visit no further tile and return false.
    TileStepper(const Scheme& scheme, Ensemble& ensemble, int threads = 0,
                core::StopToken stop = {});

    /// Threads the visits run on (visitor worker indices are below it).
    std::size_t workers() const { return workers_; }

    /// Steps every spring by `steps` steps of `dt` [s], calling `visit` after each `every`-th
    /// step (and after the last; once, unstepped, for steps = 0) for every tile; `visit` may be
    /// empty. steps >= 0, every >= 1,
    /// dt finite and > 0 (InvalidRunParams otherwise). Returns false when a stop request ended
    /// it early: the ensemble is then stepped in some tiles and not in others.
    bool step(double dt, std::int64_t steps, std::int64_t every, const TileVisitor& visit);

    /// Steps every spring by `steps` steps of `dt` [s], calling `visit` with index j after
    /// step at[j] for every tile (`at` ascending, each in [0, steps]; 0 visits the unstepped
    /// states). With `nonfinite` (one entry per spring): a spring whose q or v is first not
    /// finite after step s of this call gets first_step + s where its entry is negative (the
    /// exact step, found by replaying the piece step by step, as sim::run finds it: the
    /// nonfinite_step of a run resumed at first_step). Throws and returns as step() does.
    bool step_visiting(double dt, std::int64_t steps, std::span<const std::int64_t> at,
                       const StepVisitor& visit, std::int64_t* nonfinite = nullptr,
                       std::int64_t first_step = 0);

  private:
    const Scheme& scheme_;
    Ensemble& e_;
    std::size_t workers_ = 1;
    core::StopToken stop_;
    /// w2 = k/m and g = c/m of every spring; empty when all springs share one value (uniform_)
    std::vector<double> w2_, g_;
    double uniform_w2_ = 0, uniform_g_ = 0;
};

}  // namespace phasespace::sim

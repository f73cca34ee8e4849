#pragma once
// Windowed recording: runs stepped forward piece by piece as a caller asks for later times,
// each holding only the samples the caller still reads (an animation's frames read the tail of
// growing runs), so that memory does not grow with the length of the runs. Knows runs and
// trajectories only; which samples are still needed is the caller's to say.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/ensemble.h"
#include "sim/run.h"
#include "sim/trajectory.h"

namespace phasespace::sim {

/// Runs recorded up to a simulated time that never decreases.
///
/// until(t) gives each run as if it had been run for round(t / dt) steps (at most its
/// params.steps), recording every params.every-th step and the last: the same samples, bit for
/// bit, as a run recorded at every step and cut there. Only those samples are recorded.
///
/// After release() a run may hold a window: BatchRun::first_kept > 0, and then
///   - trajectory row 0 is sample 0 (always held),
///   - row r >= 1 is sample first_kept + r - 1,
///   - the samples are at the multiples of trajectory.every() but the last, which is at step
///     BatchRun::last_step (trajectory.step() and t() then do not give the samples' steps),
///   - BatchRun::dropped_max_abs_q holds per spring the largest finite |q| of the samples
///     not held (those 1 .. first_kept - 1).
/// first_kept = 0: the trajectory holds every sample and its steps are right.
class WindowedRecording {
  public:
    /// One run per spec, each from `initial`. params[i] is run i's over the whole run (its dt
    /// is specs[i].dt; steps, every, threads, memory_budget, stop as for sim::run).
    WindowedRecording(const std::vector<RunSpec>& specs, const Ensemble& initial,
                      const std::vector<RunParams>& params);

    /// The runs cut at simulated time t [s]; t must not decrease from one call to the next.
    /// The reference is valid until the next call of until() or release().
    const std::vector<BatchRun>& until(double t);

    /// Lets each run r drop the samples before first_needed[r] (sample 0 is always kept).
    /// Samples go in batches, once as many can go as stay: each row is moved O(1) times on
    /// average, and a run holds at most about twice what the caller reads.
    void release(const std::vector<std::size_t>& first_needed);

    /// Bytes of samples the recording holds (its trajectories' rows).
    std::size_t recorded_bytes() const;

  private:
    /// What a run needs beyond its BatchRun to continue.
    struct Progress {
        RunParams params;                     ///< of the whole run
        Ensemble at_mark;                     ///< the state at step `mark`
        std::int64_t mark = 0;                ///< the last recorded multiple of params.every
        std::int64_t steps = 0;               ///< of the last cut
        std::vector<std::int64_t> nonfinite;  ///< per spring: first non-finite step, or -1
        std::size_t capacity = 0;             ///< rows the trajectory's buffers have room for
    };
    /// Steps run i on from its mark to `steps` and records the new samples.
    void advance(std::size_t i, std::int64_t steps);

    std::vector<Progress> progress_;
    std::vector<BatchRun> cut_;
    Trajectory scratch_;  ///< the samples of one advance(), reused
};

}  // namespace phasespace::sim

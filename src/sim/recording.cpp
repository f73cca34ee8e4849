#include "sim/recording.h"
#include "core/check.h"

#include <algorithm>
#include <cmath>

namespace phasespace::sim {
namespace {

/// The trajectory row of sample `smp` of a run that holds sample 0 and the samples from
/// `first` on (first <= 1: every sample).
std::size_t row_of(std::size_t smp, std::size_t first) {
    return first <= 1 || smp == 0 ? smp : smp - first + 1;
}

/// Sizes `t` to `rows` rows keeping their values: a larger buffer (at least twice as large) is
/// allocated and the rows copied when it has fewer than `rows`. The sample steps are those of
/// `steps` steps when every sample is held (first <= 1), else only the row count is right.
void resize_rows(Trajectory& t, std::size_t& capacity, std::size_t rows, std::size_t first,
                 std::int64_t steps, std::int64_t every, double dt) {
    const std::size_t n = t.springs();
    const auto fake = [&](std::size_t r) { return static_cast<std::int64_t>(r - 1) * every; };
    if (rows > capacity) {
        const std::size_t grown = std::max({rows, 2 * capacity, std::size_t{64}});
        Trajectory bigger;
        bigger.reset(n, fake(grown), every, dt);
        const std::size_t keep = std::min(t.samples(), rows);
        std::copy_n(t.q_row(0), keep * t.stride(), bigger.q_row(0));
        std::copy_n(t.v_row(0), keep * t.stride(), bigger.v_row(0));
        t = std::move(bigger);
        capacity = grown;
    }
    t.reset(n, first <= 1 ? steps : fake(rows), every, dt);
}

}  // namespace

WindowedRecording::WindowedRecording(const std::vector<RunSpec>& specs, const Ensemble& initial,
                                     const std::vector<RunParams>& params) {
    PHASESPACE_CHECK(specs.size() == params.size());
    for (std::size_t i = 0; i < specs.size(); ++i) {
        PHASESPACE_CHECK(params[i].dt == specs[i].dt);
        Progress r;
        r.params = params[i];
        r.at_mark = initial;
        r.nonfinite.assign(initial.size(), -1);
        BatchRun b;
        b.spec = specs[i];
        b.final_state = initial;
        b.result.nonfinite_step = r.nonfinite;
        b.dropped_max_abs_q.assign(initial.size(), 0.0);
        b.trajectory.reset(initial.size(), 0, r.params.every, specs[i].dt);
        r.capacity = 1;
        std::copy(initial.q.begin(), initial.q.end(), b.trajectory.q_row(0));
        std::copy(initial.v.begin(), initial.v.end(), b.trajectory.v_row(0));
        progress_.push_back(std::move(r));
        cut_.push_back(std::move(b));
    }
}

const std::vector<BatchRun>& WindowedRecording::until(double t) {
    for (std::size_t i = 0; i < progress_.size(); ++i) {
        const std::int64_t steps = std::clamp<std::int64_t>(std::llround(t / cut_[i].spec.dt), 0,
                                                            progress_[i].params.steps);
        PHASESPACE_CHECK(steps >=
                         progress_[i].steps);  // WindowedRecording::until: time went backwards
        if (steps > progress_[i].steps) advance(i, steps);
        cut_[i].cut_time = t;
    }
    return cut_;
}

void WindowedRecording::advance(std::size_t i, std::int64_t steps) {
    Progress& r = progress_[i];
    BatchRun& b = cut_[i];
    const std::int64_t every = r.params.every;
    const std::size_t n = r.at_mark.size();
    // from the last multiple of `every`, so that the new samples are absolute multiples too
    RunParams p = r.params;
    p.steps = steps - r.mark;
    p.first_step = r.mark;  // the time of a force law that depends on t
    Ensemble e = r.at_mark;
    // resume(): a spring that overflowed in an earlier piece is non-finite at the mark, which
    // run() would refuse; it is stepped on as the single run of a still render steps it
    const RunResult res = resume(*b.spec.scheme, e, p, &scratch_);
    for (std::size_t j = 0; j < n; ++j) {
        const std::int64_t st = res.nonfinite_step[j];
        if (st >= 0 && r.nonfinite[j] < 0) r.nonfinite[j] = r.mark + st;
    }
    const auto samples = static_cast<std::size_t>(Trajectory::sample_count(steps, every));
    const std::size_t first = b.first_kept;
    resize_rows(b.trajectory, r.capacity, row_of(samples - 1, first) + 1, first, steps, every,
                b.spec.dt);
    for (std::size_t smp = 1; smp < scratch_.samples(); ++smp) {
        const std::size_t row = row_of(
            static_cast<std::size_t>((r.mark + scratch_.step(smp) + every - 1) / every), first);
        std::copy_n(scratch_.q_row(smp), n, b.trajectory.q_row(row));
        std::copy_n(scratch_.v_row(smp), n, b.trajectory.v_row(row));
    }
    r.steps = steps;
    b.last_step = steps;
    const std::int64_t mark = steps / every * every;
    if (mark != r.mark) {
        const std::size_t row = row_of(static_cast<std::size_t>(mark / every), first);
        std::copy_n(b.trajectory.q_row(row), n, r.at_mark.q.begin());
        std::copy_n(b.trajectory.v_row(row), n, r.at_mark.v.begin());
        r.mark = mark;
    }
    const std::size_t end = b.trajectory.samples() - 1;
    std::copy_n(b.trajectory.q_row(end), n, b.final_state.q.begin());
    std::copy_n(b.trajectory.v_row(end), n, b.final_state.v.begin());
    b.result.nonfinite_step = r.nonfinite;
}

void WindowedRecording::release(const std::vector<std::size_t>& first_needed) {
    for (std::size_t i = 0; i < progress_.size() && i < first_needed.size(); ++i) {
        Progress& r = progress_[i];
        BatchRun& b = cut_[i];
        const std::size_t first = std::max<std::size_t>(b.first_kept, 1);
        const std::size_t rows = b.trajectory.samples();
        const std::size_t samples = first + rows - 1;
        const std::size_t need = std::min(first_needed[i], samples - 1);
        // in batches, once as many rows can go as stay (the bound in release()'s doc)
        if (need <= first || need - first < samples - need) continue;
        const std::size_t n = r.at_mark.size(), stride = b.trajectory.stride();
        const std::size_t from = row_of(need, first);
        for (std::size_t row = 1; row < from; ++row)
            for (std::size_t j = 0; j < n; ++j) {
                const double x = b.trajectory.q_row(row)[j];
                if (std::isfinite(x))
                    b.dropped_max_abs_q[j] = std::max(b.dropped_max_abs_q[j], std::abs(x));
            }
        std::copy(b.trajectory.q_row(from), b.trajectory.q_row(0) + rows * stride,
                  b.trajectory.q_row(1));
        std::copy(b.trajectory.v_row(from), b.trajectory.v_row(0) + rows * stride,
                  b.trajectory.v_row(1));
        b.first_kept = need;
        resize_rows(b.trajectory, r.capacity, rows - (from - 1), need, r.steps, r.params.every,
                    b.spec.dt);
    }
}

std::size_t WindowedRecording::recorded_bytes() const {
    std::size_t bytes = 0;
    for (const BatchRun& b : cut_)
        bytes += b.trajectory.samples() * b.trajectory.stride() * 2 * sizeof(double);
    return bytes;
}

}  // namespace phasespace::sim

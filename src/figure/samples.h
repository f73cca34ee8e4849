#pragma once
// A run's samples by their index in the whole run, for the panels that draw them.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/error.h"
#include "sim/run.h"

namespace phasespace::figure {

/// The samples of a run with the indices of the whole run, whether its trajectory holds every
/// sample or a window of them (sim::BatchRun::first_kept), or a streamed run's first and last
/// (sim::BatchRun::initial); reading a sample that is not held
/// throws, so a frame can never be drawn from missing data.
class Samples {
  public:
    explicit Samples(const sim::BatchRun& r)
        : t_(r.trajectory),
          base_(r.first_kept),
          samples_(r.initial          ? (r.last_step > 0 ? 2 : 1)
                   : r.first_kept > 0 ? r.first_kept + r.trajectory.samples() - 1
                                      : r.trajectory.samples()),
          last_step_(r.first_kept > 0 || r.initial ? r.last_step : 0),
          dropped_max_(r.first_kept > 0 ? &r.dropped_max_abs_q : nullptr),
          initial_(r.initial.get()),
          final_(&r.final_state),
          dt_(r.initial ? r.spec.dt : r.trajectory.dt()) {}

    std::size_t samples() const { return samples_; }
    std::size_t last() const { return samples_ - 1; }
    double dt() const { return dt_; }
    /// Steps between recorded samples (a streamed run: its only step, at least 1).
    std::int64_t every() const {
        return initial_ ? std::max<std::int64_t>(last_step_, 1) : t_.every();
    }
    std::int64_t step(std::size_t s) const {
        if (initial_) return s == 0 ? 0 : last_step_;
        if (base_ == 0) return t_.step(s);
        return s + 1 == samples_ ? last_step_ : static_cast<std::int64_t>(s) * t_.every();
    }
    double t(std::size_t s) const { return static_cast<double>(step(s)) * dt_; }
    double q(std::size_t spring, std::size_t s) const {
        if (initial_) return s == 0 ? initial_->q[spring] : final_->q[spring];
        return t_.q(spring, row(s));
    }
    double v(std::size_t spring, std::size_t s) const {
        if (initial_) return s == 0 ? initial_->v[spring] : final_->v[spring];
        return t_.v(spring, row(s));
    }
    /// Sample s of every spring's q (v): the springs' values in order, as q(spring, s) and
    /// v(spring, s) read them.
    const double* q_row(std::size_t s) const {
        if (initial_) return s == 0 ? initial_->q.data() : final_->q.data();
        return t_.q_row(row(s));
    }
    const double* v_row(std::size_t s) const {
        if (initial_) return s == 0 ? initial_->v.data() : final_->v.data();
        return t_.v_row(row(s));
    }
    /// Whether sample s is held.
    bool held(std::size_t s) const { return base_ == 0 || s == 0 || s >= base_; }
    /// The largest finite |q| of a spring over every sample, held or not.
    double max_abs_q(std::size_t spring) const {
        double m = dropped_max_ != nullptr ? (*dropped_max_)[spring] : 0;
        for (std::size_t s = 0; s < samples_; ++s) {
            if (!held(s)) s = base_;
            const double x = q(spring, s);
            if (std::isfinite(x)) m = std::max(m, std::abs(x));
        }
        return m;
    }

  private:
    std::size_t row(std::size_t s) const {
        if (base_ == 0 || s == 0) return s;
        if (s < base_) throw Error("animation: sample " + std::to_string(s) + " was dropped");
        return s - base_ + 1;
    }

    const sim::Trajectory& t_;
    std::size_t base_, samples_;
    std::int64_t last_step_;
    const std::vector<double>* dropped_max_;
    const sim::Ensemble* initial_;  ///< a streamed run's sample 0, else null
    const sim::Ensemble* final_;
    double dt_;
};

}  // namespace phasespace::figure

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
/// sample or a window of them (sim::BatchRun::first_kept); reading a sample that is not held
/// throws, so a frame can never be drawn from missing data.
class Samples {
  public:
    explicit Samples(const sim::BatchRun& r)
        : t_(r.trajectory),
          base_(r.first_kept),
          samples_(r.first_kept > 0 ? r.first_kept + r.trajectory.samples() - 1
                                    : r.trajectory.samples()),
          last_step_(r.first_kept > 0 ? r.last_step : 0),
          dropped_max_(r.first_kept > 0 ? &r.dropped_max_abs_q : nullptr) {}

    std::size_t samples() const { return samples_; }
    std::size_t last() const { return samples_ - 1; }
    double dt() const { return t_.dt(); }
    std::int64_t every() const { return t_.every(); }
    std::int64_t step(std::size_t s) const {
        if (base_ == 0) return t_.step(s);
        return s + 1 == samples_ ? last_step_ : static_cast<std::int64_t>(s) * t_.every();
    }
    double t(std::size_t s) const { return static_cast<double>(step(s)) * t_.dt(); }
    double q(std::size_t spring, std::size_t s) const { return t_.q(spring, row(s)); }
    double v(std::size_t spring, std::size_t s) const { return t_.v(spring, row(s)); }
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
};

}  // namespace phasespace::figure

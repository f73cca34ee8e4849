#pragma once
// Recorded samples of a run, held as columns: sample-major (a row per recorded step), so a
// stepping tile writes contiguous memory.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "sim/pack.h"

namespace phasespace::sim {

/// A growable double buffer that is allocated once and reused; large buffers ask the kernel
/// for transparent huge pages, which makes first touch far cheaper. Contents are not
/// initialised.
class SampleBuffer {
  public:
    SampleBuffer() = default;
    ~SampleBuffer();
    SampleBuffer(const SampleBuffer&) = delete;
    SampleBuffer& operator=(const SampleBuffer&) = delete;
    SampleBuffer(SampleBuffer&& other) noexcept;
    SampleBuffer& operator=(SampleBuffer&& other) noexcept;

    /// Makes room for n doubles, keeping the allocation when it is large enough.
    void reserve(std::size_t n);
    double* data() { return data_; }
    const double* data() const { return data_; }
    std::size_t capacity() const { return capacity_; }

  private:
    double* data_ = nullptr;
    std::size_t capacity_ = 0;
    std::size_t bytes_ = 0;
};

/// Samples of every spring at steps 0, every, 2 every, ... and the last step.
class Trajectory {
  public:
    /// The sample steps of a run of `steps` steps recording every `every`-th.
    static std::vector<std::int64_t> sample_steps(std::int64_t steps, std::int64_t every);
    /// How many samples sample_steps(steps, every) holds.
    static constexpr std::int64_t sample_count(std::int64_t steps, std::int64_t every) {
        return steps / every + 1 + (steps % every != 0 ? 1 : 0);
    }
    /// Bytes a trajectory of `springs` springs and `samples` samples takes.
    static double bytes(double springs, double samples) {
        const double tile = static_cast<double>(kTileSprings);
        return std::ceil(springs / tile) * tile * samples * 16;
    }

    /// Sizes the trajectory for a run, reusing its buffers.
    void reset(std::size_t springs, std::int64_t steps, std::int64_t every, double dt);

    std::size_t springs() const { return springs_; }
    std::size_t samples() const { return steps_.size(); }
    double dt() const { return dt_; }
    std::int64_t every() const { return every_; }
    /// Step index of sample s.
    std::int64_t step(std::size_t s) const { return steps_[s]; }
    /// Time of sample s [s].
    double t(std::size_t s) const { return static_cast<double>(steps_[s]) * dt_; }

    double q(std::size_t spring, std::size_t s) const { return q_.data()[s * stride_ + spring]; }
    double v(std::size_t spring, std::size_t s) const { return v_.data()[s * stride_ + spring]; }
    /// Sample s of every spring: springs() values, then padding up to stride().
    const double* q_row(std::size_t s) const { return q_.data() + s * stride_; }
    const double* v_row(std::size_t s) const { return v_.data() + s * stride_; }
    double* q_row(std::size_t s) { return q_.data() + s * stride_; }
    double* v_row(std::size_t s) { return v_.data() + s * stride_; }
    /// Distance between rows [doubles]: springs() rounded up to whole tiles.
    std::size_t stride() const { return stride_; }

  private:
    std::size_t springs_ = 0;
    std::size_t stride_ = 0;
    double dt_ = 0;
    std::int64_t every_ = 1;
    std::vector<std::int64_t> steps_;
    SampleBuffer q_, v_;
};

}  // namespace phasespace::sim

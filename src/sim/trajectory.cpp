#include "sim/trajectory.h"
#include "core/check.h"

#include <sys/mman.h>

#include <new>
#include <utility>

namespace phasespace::sim {
namespace {
constexpr std::size_t kHugePage = std::size_t{2} << 20;
}

SampleBuffer::~SampleBuffer() {
    if (data_ != nullptr) ::munmap(data_, bytes_);
}

SampleBuffer::SampleBuffer(SampleBuffer&& other) noexcept
    : data_(std::exchange(other.data_, nullptr)),
      capacity_(std::exchange(other.capacity_, 0)),
      bytes_(std::exchange(other.bytes_, 0)) {}

SampleBuffer& SampleBuffer::operator=(SampleBuffer&& other) noexcept {
    if (this != &other) {
        if (data_ != nullptr) ::munmap(data_, bytes_);
        data_ = std::exchange(other.data_, nullptr);
        capacity_ = std::exchange(other.capacity_, 0);
        bytes_ = std::exchange(other.bytes_, 0);
    }
    return *this;
}

void SampleBuffer::reserve(std::size_t n) {
    if (n <= capacity_) return;
    if (data_ != nullptr) ::munmap(data_, bytes_);
    data_ = nullptr, capacity_ = 0, bytes_ = 0;
    const bool huge = n * sizeof(double) >= kHugePage;
    const std::size_t page = huge ? kHugePage : 4096;
    const std::size_t bytes = (n * sizeof(double) + page - 1) / page * page;
    void* p = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
    if (huge) ::madvise(p, bytes, MADV_HUGEPAGE);
    data_ = static_cast<double*>(p);
    bytes_ = bytes;
    capacity_ = bytes / sizeof(double);
}

std::vector<std::int64_t> Trajectory::sample_steps(std::int64_t steps, std::int64_t every) {
    PHASESPACE_CHECK(steps >= 0 && every >= 1);
    std::vector<std::int64_t> out;
    out.reserve(static_cast<std::size_t>(steps / every + 2));
    for (std::int64_t s = 0; s <= steps; s += every) out.push_back(s);
    if (steps % every != 0) out.push_back(steps);
    return out;
}

void Trajectory::reset(std::size_t springs, std::int64_t steps, std::int64_t every, double dt) {
    springs_ = springs;
    stride_ = (springs + kTileSprings - 1) / kTileSprings * kTileSprings;
    every_ = every;
    dt_ = dt;
    steps_ = sample_steps(steps, every);
    q_.reserve(stride_ * steps_.size());
    v_.reserve(stride_ * steps_.size());
}

}  // namespace phasespace::sim

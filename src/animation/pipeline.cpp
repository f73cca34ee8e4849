#include "animation/pipeline.h"

#include <algorithm>

namespace phasespace::animation {

PipelinedFrames::PipelinedFrames(std::unique_ptr<FrameSink> sink, int workers, int width,
                                 int height)
    : sink_(std::move(sink)) {
    for (int w = 0; w < std::max(1, workers); ++w) {
        workers_.emplace_back([this, width, height] {
            prepare_spares(width, height);
            work();
        });
    }
}

PipelinedFrames::~PipelinedFrames() { stop(); }

void PipelinedFrames::add(const io::Image& frame, std::int64_t k) {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return queue_.size() <= workers_.size() || error_; });
    rethrow();
    io::Image copy;
    if (!spare_.empty()) copy = std::move(spare_.back()), spare_.pop_back();
    if (copy.width() != frame.width() || copy.height() != frame.height())
        copy = frame;
    else
        std::copy(frame.bytes().begin(), frame.bytes().end(), copy.bytes().begin());
    queue_.emplace_back(std::move(copy), k);
    changed_.notify_all();
}

void PipelinedFrames::add_recycling(io::Image& frame, std::int64_t k) {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return queue_.size() <= workers_.size() || error_; });
    rethrow();
    io::Image next;
    if (!spare_.empty()) next = std::move(spare_.back()), spare_.pop_back();
    queue_.emplace_back(std::move(frame), k);
    frame = std::move(next);
    changed_.notify_all();
}

void PipelinedFrames::finish() {
    {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return (queue_.empty() && busy_ == 0) || error_; });
        rethrow();
    }
    stop();
    sink_->finish();
}

void PipelinedFrames::rethrow() {
    if (error_) std::rethrow_exception(error_);
}

void PipelinedFrames::stop() {
    {
        std::lock_guard lock(mutex_);
        done_ = true;
        changed_.notify_all();
    }
    for (std::thread& w : workers_)
        if (w.joinable()) w.join();
}

void PipelinedFrames::prepare_spares(int width, int height) {
    if (width <= 0 || height <= 0) return;
    for (int i = 0; i < 2; ++i) {
        io::Image spare(width, height);  // zero-filled: its pages are touched here
        std::lock_guard lock(mutex_);
        if (done_) return;
        spare_.push_back(std::move(spare));
    }
}

void PipelinedFrames::work() {
    std::unique_lock lock(mutex_);
    for (;;) {
        changed_.wait(lock, [&] { return !queue_.empty() || done_; });
        if (queue_.empty() || error_ || done_) return;  // done_: finished, or dropped
        auto [frame, k] = std::move(queue_.front());
        queue_.pop_front();
        ++busy_;
        lock.unlock();
        std::exception_ptr error;
        try {
            sink_->add(frame, k);
        } catch (...) {
            error = std::current_exception();
        }
        lock.lock();
        --busy_;
        spare_.push_back(std::move(frame));
        if (error) error_ = error;
        changed_.notify_all();
        if (error_) return;
    }
}

}  // namespace phasespace::animation

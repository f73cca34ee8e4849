#pragma once
// A bounded pool of render contexts: N worker threads, each owning one figure::SceneRenderer
// (its GL context stays on that thread), taking jobs from one queue. A client has at most one
// job waiting: a newer one replaces it and the older is answered stale.

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "figure/render.h"
#include "render/backend.h"
#include "scene/scene.h"

namespace phasespace::server {

/// Frames of a stream waiting for a slow reader: at most `capacity`; a frame pushed into a full
/// queue drops the oldest (counted), so a reader that stops reading holds neither the producer
/// nor more than `capacity` frames.
template <class T>
class DroppingQueue {
  public:
    explicit DroppingQueue(std::size_t capacity) : capacity_(std::max<std::size_t>(capacity, 1)) {}

    /// Queues `item`, dropping the oldest one when full; false once closed (item not queued).
    bool push(T item) {
        {
            const std::lock_guard lock(mutex_);
            if (closed_) return false;
            if (items_.size() >= capacity_) {
                items_.pop_front();
                ++dropped_;
            }
            items_.push_back(std::move(item));
        }
        changed_.notify_all();
        return true;
    }
    /// The oldest item, waiting for one; none once closed and empty.
    std::optional<T> pop() {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return closed_ || !items_.empty(); });
        if (items_.empty()) return std::nullopt;
        T item = std::move(items_.front());
        items_.pop_front();
        return item;
    }
    /// Ends the queue: push() refuses, pop() returns what is left, then none.
    void close() {
        {
            const std::lock_guard lock(mutex_);
            closed_ = true;
        }
        changed_.notify_all();
    }
    bool closed() const {
        const std::lock_guard lock(mutex_);
        return closed_;
    }
    /// Items dropped so far.
    std::uint64_t dropped() const {
        const std::lock_guard lock(mutex_);
        return dropped_;
    }

  private:
    std::size_t capacity_;
    mutable std::mutex mutex_;
    std::condition_variable changed_;
    std::deque<T> items_;
    std::uint64_t dropped_ = 0;
    bool closed_ = false;
};

struct RenderResult {
    enum class Status { ok, stale, busy, invalid, failed } status = Status::ok;
    std::vector<std::byte> png;  ///< the PNG bytes `phasespace render` writes for the scene
                                 ///< (a task's own bytes: a frame, a GIF, a PDF)
    std::string error;           ///< invalid, failed: one line
    double render_ms = 0;        ///< simulating and drawing [ms]
    double encode_ms = 0;        ///< PNG encoding [ms]
};

struct RenderPoolOptions {
    int contexts = 2;              ///< worker threads, each with its own GL context
    std::size_t max_waiting = 64;  ///< jobs waiting beyond this are answered busy
    render::Backend backend = render::Backend::auto_;
    figure::RenderOverrides render;
};

class RenderPool {
  public:
    explicit RenderPool(RenderPoolOptions options);
    /// Answers the waiting jobs stale and joins the workers.
    ~RenderPool();
    RenderPool(const RenderPool&) = delete;
    RenderPool& operator=(const RenderPool&) = delete;

    /// Queues `scene` for `client` (an id) at sequence number `seq`: a job of the same client
    /// still waiting is answered stale; so is this one if a newer seq of the client is queued
    /// or rendered before it starts.
    std::future<RenderResult> submit(std::uint64_t client, std::uint64_t seq, scene::Scene scene);

    /// Work run on a worker with its renderer: fills the result's bytes (and timings); what it
    /// throws is the result's error (InvalidInput: invalid, else failed).
    using Task = std::function<void(figure::SceneRenderer&, RenderResult&)>;
    /// Queues `task` as submit() queues a scene (the same stale and busy rules per `client`).
    std::future<RenderResult> submit_task(std::uint64_t client, std::uint64_t seq, Task task);

  private:
    struct Job {
        std::uint64_t client = 0, seq = 0;
        Task task;
        std::promise<RenderResult> promise;
    };
    void work();

    RenderPoolOptions options_;
    std::mutex mutex_;
    std::condition_variable wake_;
    std::deque<Job> waiting_;
    bool stopping_ = false;
    std::vector<std::thread> workers_;
};

}  // namespace phasespace::server

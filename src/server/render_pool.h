#pragma once
// A bounded pool of render contexts: N worker threads, each owning one figure::SceneRenderer
// (its GL context stays on that thread), taking jobs from one queue. A client has at most one
// job waiting: a newer one replaces it and the older is answered stale.

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <future>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "figure/render.h"
#include "render/backend.h"
#include "scene/scene.h"

namespace phasespace::server {

struct RenderResult {
    enum class Status { ok, stale, busy, invalid, failed } status = Status::ok;
    std::vector<std::byte> png;  ///< the PNG bytes `phasespace render` writes for the scene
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

  private:
    struct Job {
        std::uint64_t client = 0, seq = 0;
        scene::Scene scene;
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

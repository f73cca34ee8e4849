#include "server/render_pool.h"

#include <algorithm>
#include <exception>
#include <new>

#include "core/error.h"
#include "io/png.h"

namespace phasespace::server {

RenderPool::RenderPool(RenderPoolOptions options) : options_(std::move(options)) {
    const int n = std::clamp(options_.contexts, 1, 16);
    for (int i = 0; i < n; ++i) workers_.emplace_back([this] { work(); });
}

RenderPool::~RenderPool() {
    {
        const std::lock_guard lock(mutex_);
        stopping_ = true;
        for (Job& job : waiting_) job.promise.set_value({RenderResult::Status::stale, {}, {}});
        waiting_.clear();
    }
    wake_.notify_all();
    for (std::thread& t : workers_) t.join();
}

std::future<RenderResult> RenderPool::submit(std::uint64_t client, std::uint64_t seq,
                                             scene::Scene scene) {
    return submit_task(client, seq,
                       [s = std::move(scene)](figure::SceneRenderer& renderer, RenderResult& r) {
                           using Clock = std::chrono::steady_clock;
                           const auto t0 = Clock::now();
                           const io::Image image = renderer.render(s);
                           const auto t1 = Clock::now();
                           r.png = io::encode_png(image);
                           const auto t2 = Clock::now();
                           r.render_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
                           r.encode_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
                       });
}

std::future<RenderResult> RenderPool::submit_task(std::uint64_t client, std::uint64_t seq,
                                                  Task task) {
    Job job{client, seq, std::move(task), {}};
    std::future<RenderResult> result = job.promise.get_future();
    {
        const std::lock_guard lock(mutex_);
        const auto same = std::find_if(waiting_.begin(), waiting_.end(),
                                       [&](const Job& j) { return j.client == client; });
        if (same != waiting_.end()) {
            if (same->seq > seq) {
                job.promise.set_value({RenderResult::Status::stale, {}, {}});
                return result;
            }
            same->promise.set_value({RenderResult::Status::stale, {}, {}});
            *same = std::move(job);  // keeps the client's place in the queue
        } else if (stopping_ || waiting_.size() >= options_.max_waiting) {
            job.promise.set_value({RenderResult::Status::busy, {}, "the server is busy"});
            return result;
        } else {
            waiting_.push_back(std::move(job));
        }
    }
    wake_.notify_one();
    return result;
}

void RenderPool::work() {
    std::optional<figure::SceneRenderer> renderer;
    while (true) {
        Job job;
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [&] { return stopping_ || !waiting_.empty(); });
            if (stopping_) return;
            job = std::move(waiting_.front());
            waiting_.pop_front();
        }
        RenderResult r;
        try {
            if (!renderer) renderer.emplace(options_.backend, options_.render);
            job.task(*renderer, r);
        } catch (const InvalidInput& e) {
            r = {};
            r.status = RenderResult::Status::invalid;
            r.error = e.what();
        } catch (const std::bad_alloc&) {
            r = {};
            r.status = RenderResult::Status::failed;
            r.error = "out of memory";
        } catch (const std::exception& e) {
            r = {};
            r.status = RenderResult::Status::failed;
            r.error = e.what();
            renderer.reset();  // a context that failed is made again for the next job
        }
        job.promise.set_value(std::move(r));
    }
}

}  // namespace phasespace::server

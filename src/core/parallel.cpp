#include "core/parallel.h"

#include <atomic>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "core/check.h"

namespace phasespace::core {
namespace {

/// One parallel_for call: its items are claimed one at a time by the caller and the helpers.
struct Job {
    const std::function<void(std::size_t)>* body = nullptr;
    std::size_t count = 0;
    int helpers_wanted = 0;  ///< pool threads that may join (threads - 1)
    int helpers_joined = 0;  ///< guarded by the pool's mutex
    std::atomic<std::size_t> next{0};
    std::mutex mutex;  ///< guards the fields below
    std::condition_variable done_cv;
    std::size_t done = 0;
    int active = 0;  ///< helpers inside work(); the job outlives them
    std::exception_ptr error;

    void work() {
        std::size_t finished = 0;
        std::exception_ptr failed;
        for (std::size_t i = next++; i < count; i = next++) {
            try {
                (*body)(i);
            } catch (...) {
                if (!failed) failed = std::current_exception();
            }
            ++finished;
        }
        const std::lock_guard lock(mutex);
        done += finished;
        if (failed && !error) error = failed;
        done_cv.notify_all();
    }
};

/// Threads started on first use and kept until the process ends.
class Pool {
  public:
    ~Pool() {
        {
            const std::lock_guard lock(mutex_);
            stopping_ = true;
        }
        cv_.notify_all();
        for (std::thread& t : threads_) t.join();
    }

    void run(Job& job) {
        {
            const std::lock_guard lock(mutex_);
            start_threads(job.helpers_wanted);
            queue_.push_back(&job);
        }
        cv_.notify_all();
        job.work();
        {
            // No helper may join once every item is claimed and the caller is done with it.
            const std::lock_guard lock(mutex_);
            std::erase(queue_, &job);
        }
        std::unique_lock lock(job.mutex);
        job.done_cv.wait(lock, [&] { return job.done == job.count && job.active == 0; });
        if (job.error) std::rethrow_exception(job.error);
    }

  private:
    void start_threads(int wanted) {
        while (static_cast<int>(threads_.size()) < wanted) {
            try {
                threads_.emplace_back([this] { serve(); });
            } catch (const std::system_error&) {
                return;  // the caller does the work alone
            }
        }
    }

    void serve() {
        std::unique_lock lock(mutex_);
        while (true) {
            cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
            if (stopping_) return;
            Job& job = *queue_.front();
            if (++job.helpers_joined >= job.helpers_wanted) queue_.pop_front();
            {
                const std::lock_guard job_lock(job.mutex);
                ++job.active;
            }
            lock.unlock();
            job.work();
            {
                const std::lock_guard job_lock(job.mutex);
                --job.active;
                job.done_cv.notify_all();
            }
            lock.lock();
        }
    }

    std::mutex mutex_;
    std::condition_variable cv_;
    std::deque<Job*> queue_;
    std::vector<std::thread> threads_;
    bool stopping_ = false;
};

Pool& pool() {
    static Pool p;
    return p;
}

}  // namespace

int thread_count(int requested) {
    const int n = requested > 0 ? requested : static_cast<int>(std::thread::hardware_concurrency());
    return std::clamp(n, 1, kMaxThreads);
}

void parallel_for(std::size_t count, int threads, const std::function<void(std::size_t)>& body) {
    const auto n = static_cast<std::size_t>(thread_count(threads));
    if (count == 0) return;
    if (n <= 1 || count == 1) {
        for (std::size_t i = 0; i < count; ++i) body(i);
        return;
    }
    Job job;
    job.body = &body;
    job.count = count;
    job.helpers_wanted = static_cast<int>(std::min(n, count)) - 1;
    PHASESPACE_CHECK(job.helpers_wanted >= 1);
    pool().run(job);
}

}  // namespace phasespace::core

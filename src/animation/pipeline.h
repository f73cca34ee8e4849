#pragma once
// The hand-off between the rendering thread and the encoders: a sink whose add() queues the
// frame for worker threads, so that encoding overlaps the rendering of the next frames.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "animation/sinks.h"
#include "io/image.h"

namespace phasespace::animation {

/// Runs another sink's add() on worker threads. With one worker the frames are handed over in
/// order (a GIF); with more (PNG frames, whose add() is thread-safe and writes one file per
/// frame) they are encoded concurrently. At most workers + 1 frames wait; the output is the
/// same as without it. An error of a worker is thrown by the next add() or finish(); destroying
/// the sink waits for the frames in progress (each then whole or absent) and drops those
/// waiting. Given the frame size, each worker first makes two frame buffers for add_recycling()
/// to hand out, while the renderer is still starting up (the first frames then allocate and
/// page-fault nothing on the rendering thread).
class PipelinedFrames final : public FrameSink {
  public:
    explicit PipelinedFrames(std::unique_ptr<FrameSink> sink, int workers = 1, int width = 0,
                             int height = 0);
    ~PipelinedFrames() override;

    void add(const io::Image& frame, std::int64_t k) override;
    /// As add(), without the copy: the frame is queued and `frame` gets a spare image back.
    void add_recycling(io::Image& frame, std::int64_t k) override;
    void finish() override;

  private:
    void rethrow();
    void stop();
    void prepare_spares(int width, int height);
    void work();

    std::unique_ptr<FrameSink> sink_;
    std::mutex mutex_;
    std::condition_variable changed_;
    std::deque<std::pair<io::Image, std::int64_t>> queue_;
    std::vector<io::Image> spare_;  ///< images to reuse
    int busy_ = 0;                  ///< frames the workers are encoding
    bool done_ = false;
    std::exception_ptr error_;
    std::vector<std::thread> workers_;  ///< last: started once the rest is ready
};

}  // namespace phasespace::animation

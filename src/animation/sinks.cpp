#include "animation/sinks.h"

#include <algorithm>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "animation/frame_plan.h"
#include "animation/pipeline.h"
#include "animation/video.h"
#include "io/gif.h"
#include "io/png.h"

namespace phasespace::animation {
namespace {

/// Numbered PNG files; add() may run on several threads at once (one file per frame, each
/// written under a temporary name and renamed, so the order of completion does not matter).
class PngFrames final : public FrameSink {
  public:
    PngFrames(std::filesystem::path folder, std::int64_t frames)
        : folder_(std::move(folder)), frames_(frames) {}
    void add(const io::Image& frame, std::int64_t k) override {
        // the folder once, before any file: concurrent create_directories of one path may race
        std::call_once(folder_made_, [&] {
            std::error_code ec;
            std::filesystem::create_directories(folder_, ec);
        });
        io::write_png(folder_ / frame_name(k, frames_), frame, kFramePng);
    }
    void finish() override {}

  private:
    std::filesystem::path folder_;
    std::int64_t frames_;
    std::once_flag folder_made_;
};

class GifFrames final : public FrameSink {
  public:
    GifFrames(const std::filesystem::path& path, double fps, int loop) : path_(path) {
        options_.fps = fps;
        options_.loop = loop;
    }
    void add(const io::Image& frame, std::int64_t) override {
        if (!writer_) writer_.emplace(path_, frame.width(), frame.height(), options_);
        writer_->add_frame(frame);
    }
    void finish() override {
        if (writer_) writer_->finish();
    }

  private:
    std::filesystem::path path_;
    io::GifOptions options_;
    std::optional<io::GifWriter> writer_;
};

class VideoFrames final : public FrameSink {
  public:
    VideoFrames(const std::filesystem::path& path, double fps, bool webm, core::StopToken stop)
        : path_(path), fps_(fps), webm_(webm), stop_(stop) {
        check_ffmpeg();  // before anything is simulated or rendered
    }
    void add(const io::Image& frame, std::int64_t) override {
        if (!encoder_) {
            encoder_ =
                std::make_unique<VideoEncoder>(path_, frame.width(), frame.height(), fps_,
                                               webm_ ? VideoCodec::vp9 : VideoCodec::h264, stop_);
        }
        encoder_->add_frame(frame);
    }
    bool takes_changes() const override { return true; }
    /// Converts only the changed rectangles (the encoder keeps the last frame's yuv420p).
    void add_changes(const io::Image& frame, std::span<const render::PixelRect> changed,
                     std::int64_t k) override {
        if (!encoder_) {
            add(frame, k);
            return;
        }
        encoder_->add_frame(frame, changed);
    }
    void finish() override {
        if (encoder_) encoder_->finish();
    }

  private:
    std::filesystem::path path_;
    double fps_;
    bool webm_;
    core::StopToken stop_;
    std::unique_ptr<VideoEncoder> encoder_;
};

/// PNG encoders for frames: one per core, at most 4 (beyond that the rendering thread is the
/// bottleneck), at least 2 so that encoding never waits for one slow file write.
int png_workers() {
    return std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 2, 4);
}

}  // namespace

AnimationFormat format_of(const std::filesystem::path& output) {
    const std::string ext = output.extension().string();
    return kFormatExtensions.find(ext).value_or(AnimationFormat::frames);
}

std::unique_ptr<FrameSink> make_sink(const SinkParams& params) {
    switch (params.format) {
        case AnimationFormat::frames:
            return std::make_unique<PipelinedFrames>(
                std::make_unique<PngFrames>(params.output, params.frames), png_workers(),
                params.width, params.height);
        case AnimationFormat::gif:
            return std::make_unique<PipelinedFrames>(
                std::make_unique<GifFrames>(params.output, params.fps, params.loop), 1,
                params.width, params.height);
        case AnimationFormat::mp4:
        case AnimationFormat::webm:
            break;
    }
    return std::make_unique<VideoFrames>(params.output, params.fps,
                                         params.format == AnimationFormat::webm, params.stop);
}

}  // namespace phasespace::animation

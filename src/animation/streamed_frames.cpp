#include "animation/streamed_frames.h"

#include <string>
#include <utility>

#include "core/check.h"
#include "core/error.h"

namespace phasespace::animation {

StreamedFrames::StreamedFrames(const scene::Scene& s, figure::StreamOptions options)
    : scene_(s), options_(std::move(options)), plan_(plan_frames(s)) {
    PHASESPACE_CHECK(figure::density_streams(s));
}

void StreamedFrames::render(figure::SceneRenderer& renderer, std::int64_t k, io::Image& image) {
    PHASESPACE_CHECK(k >= 0 && k < plan_.frames);
    if (renderer_ != &renderer) {
        frames_.emplace(renderer, scene_);
        renderer_ = &renderer;
    }
    if (!stream_ || k < frame_) {
        stream_.reset();  // the old stream's memory goes before the new one's comes
        frame_ = -1;
        auto stream = std::make_unique<figure::DensityStream>(scene_, options_);
        render::Canvas& canvas = renderer.canvas_for(scene_);
        stream->bin_for(canvas.font(), canvas.scale());
        stream_ = std::move(stream);
    }
    try {
        const std::vector<sim::BatchRun>& runs = stream_->until(plan_.time(k));
        frames_->render(runs, &image, stream_.get());
    } catch (...) {
        stream_.reset();  // stepped in some tiles and not in others
        frame_ = -1;
        throw;
    }
    frame_ = k;
}

}  // namespace phasespace::animation

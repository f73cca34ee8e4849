#pragma once
// Where an animation's frames go, one at a time: numbered PNG files, a GIF, or a video through
// ffmpeg; each file is written under a temporary name, so none is ever left half-written.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>

#include "core/names.h"
#include "core/stop.h"
#include "io/image.h"
#include "render/canvas.h"

namespace phasespace::animation {

enum class AnimationFormat { frames, gif, mp4, webm };

/// The file extensions of the formats that are one file (frames is a folder).
inline constexpr auto kFormatExtensions = name_table<AnimationFormat>({
    {AnimationFormat::gif, ".gif"},
    {AnimationFormat::mp4, ".mp4"},
    {AnimationFormat::webm, ".webm"},
});

/// The format a path's extension names: .gif, .mp4, .webm, anything else a folder of frames.
AnimationFormat format_of(const std::filesystem::path& output);

/// Where frames go, one at a time.
class FrameSink {
  public:
    virtual ~FrameSink() = default;
    virtual void add(const io::Image& frame, std::int64_t k) = 0;
    /// add() of a frame the caller is done with: `frame` may be swapped for another image (of
    /// any size and content) that the caller renders its next frame into.
    virtual void add_recycling(io::Image& frame, std::int64_t k) { add(frame, k); }
    /// Whether the sink takes frames by add_changes() (then without a copy).
    virtual bool takes_changes() const { return false; }
    /// add() of a frame that differs from the last frame added only in `changed`.
    virtual void add_changes(const io::Image& frame, std::span<const render::PixelRect> changed,
                             std::int64_t k) {
        (void)changed;
        add(frame, k);
    }
    /// Completes the output; a sink destroyed before finish() leaves no partial file.
    virtual void finish() = 0;
};

struct SinkParams {
    std::filesystem::path output;  ///< the folder of frames, or the GIF or video file
    AnimationFormat format = AnimationFormat::gif;
    double fps = 30;
    std::int64_t frames = 1;  ///< the animation's frame count (the digits of PNG frame names)
    int loop = 0;             ///< GIF loop count (0 = forever)
    /// the frame size when known (else 0): lets the sink prepare frame buffers of that size
    int width = 0, height = 0;
    /// a video sink's waits on ffmpeg end when it asks to stop (core::Interrupted)
    core::StopToken stop;
};

/// The sink of params.format. PNG frames and GIFs are encoded on worker threads while the next
/// frames render (PipelinedFrames); a video sink checks for ffmpeg before anything is rendered.
std::unique_ptr<FrameSink> make_sink(const SinkParams& params);

}  // namespace phasespace::animation

#pragma once
// Videos read frame by frame through an `ffmpeg` child process (Debian package ffmpeg): the
// decoded frames come back as RGBA8 over a pipe, one frame in memory at a time.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/process.h"
#include "core/stop.h"
#include "io/image.h"

namespace phasespace::io {

/// Whether `path` names a video by its extension (.mp4, .m4v, .mov, .mkv, .webm): what
/// VideoReader is for.
bool is_video_path(const std::filesystem::path& path);

/// The frames of one video, decoded by ffmpeg into a pipe as PAM images (a short text header,
/// then the frame's RGBA8 bytes row by row: raw RGBA with its size stated), read one at a time:
/// memory stays one frame whatever the video's length. Every frame the file holds is given once
/// (`-fps_mode passthrough`: none duplicated or dropped to a frame rate). Destroying an
/// unfinished reader ends ffmpeg (SIGTERM, then SIGKILL).
class VideoReader {
  public:
    /// Starts ffmpeg on `file`. Throws UnreadableImage (exit 3) when the file does not exist,
    /// Error (exit 5, environment failure) when ffmpeg is not on PATH.
    explicit VideoReader(std::filesystem::path file, core::StopToken stop = {});
    ~VideoReader();
    VideoReader(const VideoReader&) = delete;
    VideoReader& operator=(const VideoReader&) = delete;

    /// The next frame into `frame`; false after the last. Throws UnreadableImage (exit 3) naming
    /// the file with the last lines ffmpeg wrote when it cannot decode it (not a video, no
    /// video stream, truncated), Interrupted when `stop` asks to stop.
    bool next(Image& frame);

    /// Frames given so far.
    int frames() const { return frames_; }

  private:
    /// Reads exactly `n` bytes; false at a clean end of the stream before the first byte. Small
    /// reads (a PAM header, a byte at a time) come from a buffer filled 64 KiB at a time, large
    /// ones (a frame's pixels) from the pipe straight into `out`.
    bool read_exact(unsigned char* out, std::size_t n);
    /// Reads up to `n` bytes from the pipe (waiting for them, or for the stop token); 0 at the
    /// end of the stream.
    std::size_t read_some(unsigned char* out, std::size_t n);
    /// Ends ffmpeg and throws UnreadableImage naming the file, `what` and ffmpeg's last lines.
    [[noreturn]] void fail(const std::string& what);

    std::filesystem::path file_, log_;
    core::StopToken stop_;
    int pipe_ = -1;
    int frames_ = 0;
    std::vector<unsigned char> buffer_;  ///< bytes read ahead: [buffer_at_, buffer_end_)
    std::size_t buffer_at_ = 0, buffer_end_ = 0;
    std::optional<core::Child> ffmpeg_;
};

/// Receives an animation's frames: the 1-based frame number and the pixels.
using AnimationSink = std::function<void(std::int64_t number, const Image& frame)>;

/// Reads the frames of an animation at `path` in order, giving each to `sink`, and returns their
/// count: a folder of PNG frames (its .png files in name order), a video (`kind` "mp4", or a
/// video extension: VideoReader, one frame in memory at a time) or a GIF (decoded whole).
/// Throws UnreadableImage (exit 3) for a folder without PNG frames and for unreadable files,
/// Error (exit 5) when a video needs ffmpeg and there is none.
std::int64_t read_animation(const std::filesystem::path& path, const std::string& kind,
                            const AnimationSink& sink, core::StopToken stop = {});

}  // namespace phasespace::io

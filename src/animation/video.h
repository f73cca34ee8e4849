#pragma once
// Videos through an ffmpeg child process: frames piped to its standard input as raw yuv420p.

#include <array>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "core/process.h"
#include "io/image.h"
#include "render/canvas.h"

namespace phasespace::animation {

enum class VideoCodec {
    h264,  ///< MP4: H.264, yuv420p (BT.709, limited range), even sizes (padded), +faststart
    vp9,   ///< WebM: VP9, yuv420p (BT.709, limited range), even sizes (padded)
};

/// The path of `ffmpeg` on PATH; throws Error (exit code 1) naming the Debian package when
/// there is none.
std::filesystem::path check_ffmpeg();

/// One video being encoded: frames are written to ffmpeg as they come (nothing is kept), into a
/// temporary file renamed into place by finish(). Destroying an unfinished encoder stops
/// ffmpeg (SIGTERM to its process group, SIGKILL after kGraceSeconds) and removes the
/// temporary files. A failing ffmpeg throws Error with the tail of its standard error. Every
/// wait (a frame written to a pipe ffmpeg stops reading, ffmpeg's exit) also ends when `stop`
/// asks to: core::Interrupted "DESTINATION was not written".
class VideoEncoder {
  public:
    VideoEncoder(std::filesystem::path destination, int width, int height, double fps,
                 VideoCodec codec, core::StopToken stop = {});
    /// How long ffmpeg has to end after SIGTERM before SIGKILL [s].
    static constexpr double kGraceSeconds = 0.5;
    ~VideoEncoder();
    VideoEncoder(const VideoEncoder&) = delete;
    VideoEncoder& operator=(const VideoEncoder&) = delete;

    void add_frame(const io::Image& frame);
    /// add_frame() of a frame that differs from the last one added only in `changed`: only
    /// those rectangles are converted (the rest of the last frame's yuv420p stays).
    void add_frame(const io::Image& frame, std::span<const render::PixelRect> changed);
    void finish();

  private:
    [[noreturn]] void fail(const std::string& what);
    /// Converts `frame` (only the rectangles that changed since the frame its buffer holds,
    /// given `changed`) and hands it to the writer thread once that is done with the last.
    void submit(const io::Image& frame, const std::span<const render::PixelRect>* changed);
    /// Waits until the writer thread wrote the last frame; throws what it met.
    void wait_writer();
    /// Ends the writer thread (a write in progress is dropped).
    void stop_writer();
    enum class WriteEnd { ok, broken, stopped };
    /// The writer thread: each frame handed over written to ffmpeg.
    void write_loop();
    WriteEnd write_all(std::span<const std::uint8_t> bytes);
    [[noreturn]] void interrupted();
    /// Closes the pipe and waits for ffmpeg to end.
    core::ChildExit wait_child();

    std::filesystem::path destination_, target_, temporary_, log_;  ///< target_: links followed
    std::filesystem::path private_dir_;  ///< the temporary folder of a device or pipe output
    int width_, height_;
    int pipe_ = -1;
    core::StopToken stop_;
    std::optional<core::Child> ffmpeg_;
    /// Two frames as yuv420p, taken in turn: one is written while the next is converted.
    std::array<std::vector<std::uint8_t>, 2> yuv_;
    std::array<bool, 2> yuv_valid_{};              ///< each holds a frame (the one before the last)
    int next_ = 0;                                 ///< the buffer of the next frame
    std::vector<render::PixelRect> last_changed_;  ///< where the last frame changed
    bool last_whole_ = true;                       ///< the last frame came with no rectangles
    // the writer thread and what it is handed
    std::mutex mutex_;
    std::condition_variable job_changed_;
    const std::vector<std::uint8_t>* job_ = nullptr;  ///< the frame being written, or none
    WriteEnd write_end_ = WriteEnd::ok;               ///< how the last write ended
    bool quit_ = false;
    int quit_fd_ = -1;    ///< an eventfd that ends a write waiting for ffmpeg
    std::thread writer_;  ///< last: started once the rest is ready
};

}  // namespace phasespace::animation

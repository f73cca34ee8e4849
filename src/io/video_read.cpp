// Videos read through ffmpeg: PAM frames on a pipe, parsed and handed out one at a time.
#include "io/video_read.h"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>
#include <vector>

#include "io/gif_read.h"
#include "io/png.h"
#include "io/temp_dir.h"

namespace phasespace::io {
namespace {

namespace fs = std::filesystem;

/// The last `lines` non-empty lines of ffmpeg's log at `path` (each cut at 300 characters),
/// joined by "; ".
std::string tail_of(const fs::path& path, std::size_t lines) {
    std::string out;
    for (const std::string& line : last_lines(path, lines)) {
        if (!out.empty()) out += "; ";
        out += line.substr(0, 300);
    }
    return out;
}

}  // namespace

bool is_video_path(const fs::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext == ".mp4" || ext == ".m4v" || ext == ".mov" || ext == ".mkv" || ext == ".webm";
}

VideoReader::VideoReader(fs::path file, core::StopToken stop)
    : file_(std::move(file)), stop_(stop) {
    std::error_code ec;
    if (!fs::is_regular_file(file_, ec)) {
        throw UnreadableImage(UnreadableImage::Reason::missing,
                              "cannot read video '" + file_.string() + "': no such file");
    }
    const fs::path ffmpeg = find_on_path("ffmpeg");
    if (ffmpeg.empty()) {
        throw Error("cannot read video '" + file_.string() +
                    "': ffmpeg is not on PATH; reading MP4 and other videos needs it (Debian: "
                    "apt-get install ffmpeg)");
    }
    std::string pattern = (fs::temp_directory_path(ec) / "phasespace-ffmpeg-XXXXXX").string();
    const int log_fd = ::mkstemp(pattern.data());
    if (log_fd < 0) {
        throw Error("cannot read video '" + file_.string() +
                    "': cannot create a temporary file: " + std::strerror(errno));
    }
    ::close(log_fd);
    log_ = pattern;
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) {
        throw Error("cannot read video '" + file_.string() + "': " + std::strerror(errno));
    }
    core::SpawnOptions spawn;
    spawn.argv = {ffmpeg.string(), "-hide_banner", "-nostdin", "-loglevel", "error",       "-i",
                  file_.string(),  "-map",         "0:v:0",    "-fps_mode", "passthrough", "-f",
                  "image2pipe",    "-c:v",         "pam",      "-pix_fmt",  "rgba",        "-"};
    spawn.stdout_fd = fds[1];
    spawn.stderr_path = log_.string();
    spawn.own_process_group = true;
    try {
        ffmpeg_.emplace(spawn);
    } catch (const Error& e) {
        ::close(fds[0]);
        ::close(fds[1]);
        fs::remove(log_, ec);
        throw Error("cannot read video '" + file_.string() + "': " + e.what());
    }
    ::close(fds[1]);
    pipe_ = fds[0];
}

VideoReader::~VideoReader() {
    if (pipe_ >= 0) ::close(pipe_);
    if (ffmpeg_) ffmpeg_->terminate(0.5);
    ffmpeg_.reset();
    std::error_code ec;
    fs::remove(log_, ec);
}

std::size_t VideoReader::read_some(unsigned char* out, std::size_t n) {
    while (true) {
        if (stop_.requested())
            throw core::Interrupted(stop_.signal(), file_.string() + " not read");
        pollfd fds[2] = {{pipe_, POLLIN, 0}, {stop_.wake_fd(), POLLIN, 0}};
        if (::poll(fds, stop_.wake_fd() >= 0 ? 2 : 1, -1) < 0 && errno != EINTR) {
            fail(std::strerror(errno));
        }
        if (fds[0].revents == 0) continue;  // woken by the stop token (or EINTR): look again
        const ssize_t got = ::read(pipe_, out, n);
        if (got >= 0) return std::size_t(got);
        if (errno != EINTR && errno != EAGAIN) fail(std::strerror(errno));
    }
}

bool VideoReader::read_exact(unsigned char* out, std::size_t n) {
    constexpr std::size_t kBuffer = std::size_t{64} << 10;
    std::size_t done = 0;
    while (done < n) {
        if (buffer_at_ < buffer_end_) {
            const std::size_t take = std::min(n - done, buffer_end_ - buffer_at_);
            std::memcpy(out + done, buffer_.data() + buffer_at_, take);
            buffer_at_ += take, done += take;
            continue;
        }
        const bool direct = n - done >= kBuffer;
        if (!direct && buffer_.empty()) buffer_.resize(kBuffer);
        const std::size_t got =
            direct ? read_some(out + done, n - done) : read_some(buffer_.data(), buffer_.size());
        if (got == 0) {
            if (done == 0) return false;
            fail("a frame ends early");
        }
        if (direct) {
            done += got;
        } else {
            buffer_at_ = 0, buffer_end_ = got;
        }
    }
    return true;
}

void VideoReader::fail(const std::string& what) {
    if (pipe_ >= 0) ::close(pipe_), pipe_ = -1;
    core::ChildExit exit;
    if (ffmpeg_) exit = ffmpeg_->wait(10, stop_, 0.5);
    ffmpeg_.reset();
    const std::string tail = tail_of(log_, 3);
    throw UnreadableImage(UnreadableImage::Reason::corrupt,
                          "cannot read video '" + file_.string() + "': " + what + " (ffmpeg " +
                              exit.describe() + ")" + (tail.empty() ? "" : ": " + tail));
}

bool VideoReader::next(Image& frame) {
    if (pipe_ < 0) return false;
    // the PAM header: "P7\n" then "KEY value" lines up to "ENDHDR\n"
    std::string header;
    unsigned char ch = 0;
    if (!read_exact(&ch, 1)) {
        ::close(pipe_), pipe_ = -1;
        const core::ChildExit exit = ffmpeg_->wait(60, stop_, 0.5);
        ffmpeg_.reset();
        if (exit.how == core::ChildExit::How::stopped) {
            throw core::Interrupted(stop_.signal(), file_.string() + " not read");
        }
        if (exit.how != core::ChildExit::How::exited || exit.code != 0 || frames_ == 0) {
            const std::string tail = tail_of(log_, 3);
            throw UnreadableImage(UnreadableImage::Reason::corrupt,
                                  "cannot read video '" + file_.string() +
                                      "': " + (frames_ == 0 ? "no frames" : "decoding failed") +
                                      " (ffmpeg " + exit.describe() + ")" +
                                      (tail.empty() ? "" : ": " + tail));
        }
        return false;
    }
    header.push_back(char(ch));
    while (!header.ends_with("ENDHDR\n")) {
        if (header.size() > 256) fail("not a PAM frame from ffmpeg");
        if (!read_exact(&ch, 1)) fail("a frame header ends early");
        header.push_back(char(ch));
    }
    if (!header.starts_with("P7\n")) fail("not a PAM frame from ffmpeg");
    std::istringstream lines(header.substr(3));
    long width = 0, height = 0, depth = 0, maxval = 0;
    for (std::string key; lines >> key;) {
        if (key == "WIDTH")
            lines >> width;
        else if (key == "HEIGHT")
            lines >> height;
        else if (key == "DEPTH")
            lines >> depth;
        else if (key == "MAXVAL")
            lines >> maxval;
        else if (key != "ENDHDR")
            lines.ignore(256, '\n');
    }
    if (width < 1 || height < 1 || width > 16384 || height > 16384 || depth != 4 || maxval != 255) {
        fail("an unexpected frame format (" + std::to_string(width) + "x" + std::to_string(height) +
             ", depth " + std::to_string(depth) + ")");
    }
    Image image(int(width), int(height), uninitialized);
    const std::span<std::uint8_t> bytes = image.bytes();
    if (!read_exact(bytes.data(), bytes.size())) fail("a frame ends early");
    frame = std::move(image);
    ++frames_;
    return true;
}

std::int64_t read_animation(const fs::path& path, const std::string& kind,
                            const AnimationSink& sink, core::StopToken stop) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
        std::vector<fs::path> files;
        for (const auto& e : fs::directory_iterator(path)) {
            if (e.is_regular_file() && e.path().extension() == ".png") files.push_back(e.path());
        }
        std::sort(files.begin(), files.end());
        if (files.empty()) {
            throw UnreadableImage(UnreadableImage::Reason::missing,
                                  path.string() + ": a folder without PNG frames");
        }
        std::int64_t n = 0;
        for (const fs::path& f : files) {
            if (stop.requested())
                throw core::Interrupted(stop.signal(), path.string() + " not read");
            sink(++n, read_png(f));
        }
        return n;
    }
    if (kind == "mp4" || is_video_path(path)) {
        VideoReader video(path, stop);
        Image frame;
        while (video.next(frame)) sink(video.frames(), frame);
        return video.frames();
    }
    const GifAnimation gif = read_gif(path);
    for (std::size_t k = 0; k < gif.frames.size(); ++k) sink(std::int64_t(k) + 1, gif.frames[k]);
    return std::int64_t(gif.frames.size());
}

}  // namespace phasespace::io

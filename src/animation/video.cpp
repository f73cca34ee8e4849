#include "animation/video.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <span>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "animation/yuv.h"
#include "core/error.h"
#include "io/atomic_file.h"
#include "io/temp_dir.h"

extern char** environ;

namespace phasespace::animation {
namespace {

/// The environment ffmpeg runs in: ours, with glibc's malloc keeping blocks of up to 32 MiB on
/// its heap. ffmpeg allocates each frame's packet anew; left to glibc's adaptive threshold, a
/// 1080p frame was now and then mmap'ed and unmapped each time, and the pipe's data copied into
/// fresh pages: the 1080p60 MP4 took 6.8-7.6 s with 205 000 page faults written into
/// /tmp/abcdefghijklmnop/, 3.6 s with 12 000 into /tmp/dcmp/ (the argument's length moved
/// ffmpeg's heap), and 3.2-3.5 s into any folder with the tunables. A GLIBC_TUNABLES of the
/// caller's comes last, so that its own settings win.
std::vector<std::string> ffmpeg_environment() {
    std::string tunables =
        "glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=134217728";
    std::vector<std::string> env;
    for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
        const std::string_view entry(*e);
        constexpr std::string_view name = "GLIBC_TUNABLES=";
        if (entry.starts_with(name)) {
            if (entry.size() > name.size()) tunables.append(":").append(entry.substr(name.size()));
        } else {
            env.emplace_back(entry);
        }
    }
    env.push_back("GLIBC_TUNABLES=" + tunables);
    return env;
}

/// The last `lines` non-empty lines of a log, joined with " | " (one line for a message).
std::string tail_of(const std::filesystem::path& path, std::size_t lines) {
    std::string out;
    for (const std::string& line : io::last_lines(path, lines)) {
        if (!out.empty()) out += " | ";
        out += line;
    }
    return out;
}

std::string number_text(double x) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    return buf;
}

}  // namespace

std::filesystem::path check_ffmpeg() {
    if (std::filesystem::path exe = io::find_on_path("ffmpeg"); !exe.empty()) return exe;
    throw Error(
        "ffmpeg is not on PATH; MP4 and WebM output need it (Debian: apt-get install ffmpeg), "
        "or write a GIF (-o NAME.gif) or PNG frames (--format frames)");
}

VideoEncoder::VideoEncoder(std::filesystem::path destination, int width, int height, double fps,
                           VideoCodec codec, core::StopToken stop)
    : destination_(std::move(destination)), width_(width), height_(height), stop_(stop) {
    const std::filesystem::path ffmpeg = check_ffmpeg();
    std::error_code ec;
    const bool stream = io::is_stream_output(destination_);
    // a symlink is written through (as io::AtomicFile does): the video replaces its target
    if (!stream) target_ = io::written_path(destination_);
    if (!stream && target_.has_parent_path() &&
        (std::filesystem::create_directories(target_.parent_path(), ec), ec)) {
        throw WriteError("cannot write '" + destination_.string() + "': cannot create folder '" +
                         target_.parent_path().string() + "': " + ec.message());
    }
    std::string stem = ".";  // piecewise: GCC 12 -O3 warns falsely (-Wrestrict) on "." + string
    stem += destination_.filename().string();
    stem += ".tmp-";
    stem += std::to_string(::getpid());
    if (stream) {
        // a device, pipe or stdout is never replaced: ffmpeg writes a private temporary file
        // (it seeks for +faststart) whose bytes finish() writes to the destination, checked
        std::string pattern =
            (std::filesystem::temp_directory_path(ec) / "phasespace-video-XXXXXX").string();
        if (::mkdtemp(pattern.data()) == nullptr) {
            throw WriteError("cannot write '" + destination_.string() +
                             "': cannot create a temporary folder: " + std::strerror(errno));
        }
        private_dir_ = pattern;
        temporary_ = private_dir_ / ("video" + destination_.extension().string());
        if (temporary_.extension().empty())
            temporary_ += codec == VideoCodec::h264 ? ".mp4" : ".webm";
        log_ = private_dir_ / "ffmpeg.log";
    } else {
        temporary_ = target_.parent_path() / (stem + destination_.extension().string());
        log_ = target_.parent_path() / (stem + ".log");
    }
    std::vector<std::string> args = {
        ffmpeg.string(),
        "-hide_banner",
        "-nostdin",
        "-loglevel",
        "error",
        "-y",
        "-f",
        "rawvideo",
        "-pix_fmt",
        "yuv420p",
        "-s",
        std::to_string(width + width % 2) + "x" + std::to_string(height + height % 2),
        "-framerate",
        number_text(fps),
        "-i",
        "-"};
    // The frames come as yuv420p, converted here (rgba_to_yuv420: BT.709, limited range, even
    // sizes padded black), and are tagged so: a player and ffmpeg's own decoding take them back
    // to the same RGB. ffmpeg converting RGBA itself (swscale, BT.601 and untagged, which players
    // read as BT.709 at HD sizes) was more than half of its time at 1920 x 1080 (300 frames:
    // 3.1 s of CPU fed RGBA, 1.4 s fed yuv420p), and the pipe carried 2.7x the bytes.
    for (const char* a : {"-colorspace", "bt709", "-color_primaries", "bt709", "-color_trc",
                          "iec61966-2-1", "-color_range", "tv"})
        args.emplace_back(a);
    if (codec == VideoCodec::h264) {
        // x264's ultrafast preset: at 1920 x 1080 it encodes 2x faster than the default (medium)
        // and keeps SSIM >= 0.999 against the PNG frames on the lecture scenes (README,
        // Performance); the files are about 2.7x larger (~1 KB a frame of euler-spirals at 1080p).
        // One x264 thread: the same bytes on every machine (frame threads, 1.5 per core by
        // default, change the stream), and on 2 cores 12 % less CPU (the 1080p60 euler-spirals:
        // 3.3-3.4 s of CPU against 3.8-3.9 s; wall 3.1-3.4 s either way at load 1.2-1.5, 4.8-5.7
        // s against 6.9-7.3 s at load 2.5-4), since ffmpeg then encodes on one core while
        // phasespace renders on the other (the frames go to it on a writer thread)
        for (const char* a : {"-c:v", "libx264", "-preset", "ultrafast", "-threads", "1",
                              "-movflags", "+faststart", "-f", "mp4"})
            args.emplace_back(a);
    } else {
        for (const char* a : {"-c:v", "libvpx-vp9", "-b:v", "0", "-crf", "32", "-f", "webm"})
            args.emplace_back(a);
    }
    args.push_back(temporary_.string());
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) {
        throw Error(destination_.string() + ": cannot start ffmpeg (" + std::strerror(errno) + ")");
    }
    // a frame is megabytes: a 1 MiB pipe (Linux's default cap for unprivileged processes)
    // takes it in 8 writes instead of 128 of the default 64 KiB, each a switch to ffmpeg and back
    (void)::fcntl(fds[1], F_SETPIPE_SZ, 1 << 20);  // a refusal only keeps the default
    // a dying ffmpeg must give EPIPE on write, not kill us
    std::signal(SIGPIPE, SIG_IGN);
    try {
        core::SpawnOptions spawn;
        spawn.argv = args;
        spawn.stdin_fd = fds[0];
        spawn.stderr_path = log_.string();
        spawn.own_process_group = true;  // ending it ends what it started (a wrapper's children)
        spawn.environment = ffmpeg_environment();
        ffmpeg_.emplace(spawn);
    } catch (const Error& e) {
        ::close(fds[0]);
        ::close(fds[1]);
        throw Error(destination_.string() + ": " + e.what());
    }
    ::close(fds[0]);
    pipe_ = fds[1];
    // non-blocking: a frame is written as ffmpeg takes it, between polls that also watch the
    // stop token, so that an ffmpeg that stops reading cannot hold the command
    ::fcntl(pipe_, F_SETFL, ::fcntl(pipe_, F_GETFL) | O_NONBLOCK);
    // frame N is written to ffmpeg on a thread of its own while frame N + 1 renders
    quit_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
    if (quit_fd_ < 0) {
        throw Error(destination_.string() + ": cannot start ffmpeg (" + std::strerror(errno) + ")");
    }
    writer_ = std::thread([this] { write_loop(); });
}

VideoEncoder::~VideoEncoder() {
    stop_writer();
    if (quit_fd_ >= 0) ::close(quit_fd_);
    if (pipe_ >= 0) ::close(pipe_);
    if (ffmpeg_) ffmpeg_->terminate(kGraceSeconds);  // still running: SIGTERM, then SIGKILL
    ffmpeg_.reset();
    std::error_code ec;
    std::filesystem::remove(temporary_, ec);
    std::filesystem::remove(log_, ec);
    if (!private_dir_.empty()) std::filesystem::remove_all(private_dir_, ec);
}

core::ChildExit VideoEncoder::wait_child() {
    stop_writer();
    if (pipe_ >= 0) ::close(pipe_), pipe_ = -1;
    if (!ffmpeg_) return {};
    const core::ChildExit exit =
        ffmpeg_->wait(std::numeric_limits<double>::infinity(), stop_, kGraceSeconds);
    ffmpeg_.reset();
    if (exit.how == core::ChildExit::How::stopped) interrupted();
    return exit;
}

void VideoEncoder::interrupted() {
    throw core::Interrupted(stop_.signal(), destination_.string() + " was not written");
}

void VideoEncoder::fail(const std::string& what) {
    const core::ChildExit exit = wait_child();
    const std::string tail = tail_of(log_, 3);
    throw Error(destination_.string() + ": ffmpeg " + what + " (" + exit.describe() + ")" +
                (tail.empty() ? "" : ": " + tail));
}

void VideoEncoder::add_frame(const io::Image& frame) { submit(frame, nullptr); }

void VideoEncoder::add_frame(const io::Image& frame, std::span<const render::PixelRect> changed) {
    submit(frame, &changed);
}

void VideoEncoder::submit(const io::Image& frame,
                          const std::span<const render::PixelRect>* changed) {
    if (frame.width() != width_ || frame.height() != height_) {
        throw Error(destination_.string() + ": a frame of another size");
    }
    // the buffer (not the one being written) holds the frame before the last: this one differs
    // from it only where the last one and this one changed
    std::vector<std::uint8_t>& yuv = yuv_[next_];
    if (changed == nullptr || !yuv_valid_[next_] || last_whole_) {
        rgba_to_yuv420(frame, yuv);
    } else {
        for (const render::PixelRect& r : last_changed_)
            rgba_to_yuv420_rect(frame, yuv, r.x0, r.y0, r.x1, r.y1);
        for (const render::PixelRect& r : *changed)
            rgba_to_yuv420_rect(frame, yuv, r.x0, r.y0, r.x1, r.y1);
    }
    yuv_valid_[next_] = true;
    last_whole_ = changed == nullptr;
    if (changed != nullptr) last_changed_.assign(changed->begin(), changed->end());
    wait_writer();
    {
        const std::lock_guard lock(mutex_);
        job_ = &yuv;
    }
    job_changed_.notify_all();
    next_ ^= 1;
}

void VideoEncoder::wait_writer() {
    std::unique_lock lock(mutex_);
    job_changed_.wait(lock, [&] { return job_ == nullptr; });
    const WriteEnd end = write_end_;
    lock.unlock();
    if (end == WriteEnd::broken) fail("stopped reading frames");
    if (end == WriteEnd::stopped) interrupted();
}

void VideoEncoder::stop_writer() {
    if (!writer_.joinable()) return;
    {
        const std::lock_guard lock(mutex_);
        quit_ = true;
    }
    job_changed_.notify_all();
    const std::uint64_t one = 1;
    (void)!::write(quit_fd_, &one, sizeof one);  // wakes a write waiting for ffmpeg
    writer_.join();
}

void VideoEncoder::write_loop() {
    for (;;) {
        const std::vector<std::uint8_t>* job = nullptr;
        {
            std::unique_lock lock(mutex_);
            job_changed_.wait(lock, [&] { return job_ != nullptr || quit_; });
            if (quit_) return;
            job = job_;
        }
        const WriteEnd end = write_all(*job);
        {
            const std::lock_guard lock(mutex_);
            job_ = nullptr;
            write_end_ = end;
        }
        job_changed_.notify_all();
        if (end != WriteEnd::ok) return;
    }
}

VideoEncoder::WriteEnd VideoEncoder::write_all(std::span<const std::uint8_t> bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
        if (stop_.requested()) return WriteEnd::stopped;
        const ssize_t n = ::write(pipe_, bytes.data() + done, bytes.size() - done);
        if (n > 0) {
            done += static_cast<std::size_t>(n);
        } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
            pollfd fds[3] = {
                {pipe_, POLLOUT, 0}, {stop_.wake_fd(), POLLIN, 0}, {quit_fd_, POLLIN, 0}};
            (void)::poll(fds, 3, -1);  // EINTR: look again
            if (fds[2].revents != 0) return WriteEnd::stopped;
        } else {
            return WriteEnd::broken;
        }
    }
    return WriteEnd::ok;
}

void VideoEncoder::finish() {
    wait_writer();  // the last frame written (or its failure thrown)
    const core::ChildExit exit = wait_child();
    if (exit.how != core::ChildExit::How::exited || exit.code != 0) {
        const std::string tail = tail_of(log_, 3);
        throw Error(destination_.string() + ": ffmpeg failed (" + exit.describe() + ")" +
                    (tail.empty() ? "" : ": " + tail));
    }
    // through the one output mechanism: a device or pipe gets the bytes (every write checked),
    // a file gets them under a temporary name, fsync'ed and renamed
    if (private_dir_.empty()) {
        const int fd = ::open(temporary_.c_str(), O_RDONLY | O_CLOEXEC);
        const bool synced = fd >= 0 && ::fsync(fd) == 0;
        const int err = errno;
        if (fd >= 0) ::close(fd);
        if (!synced) {
            throw WriteError("cannot write '" + destination_.string() +
                             "': fsync: " + std::strerror(err));
        }
        std::error_code ec;
        std::filesystem::rename(temporary_, target_, ec);
        if (ec) {
            throw WriteError("cannot write '" + destination_.string() +
                             "': rename: " + ec.message());
        }
        return;
    }
    const int fd = ::open(temporary_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw Error(destination_.string() + ": ffmpeg wrote no video");
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};
    io::AtomicFile out(destination_);
    std::vector<std::byte> chunk(std::size_t{1} << 20);
    for (;;) {
        const ssize_t n = ::read(fd, chunk.data(), chunk.size());
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) throw Error(destination_.string() + ": cannot read the video ffmpeg wrote");
        if (n == 0) break;
        out.write(std::span(chunk.data(), static_cast<std::size_t>(n)));
    }
    out.commit();
}

}  // namespace phasespace::animation

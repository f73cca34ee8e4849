// A scene animated frame by frame into PNG files, a GIF or a video (animate_scene).
#include "animation/animate.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "analysis/energy.h"
#include "animation/video.h"
#include "core/error.h"
#include "core/stop.h"
#include "figure/scene_figure.h"
#include "io/gif.h"
#include "io/png.h"

namespace phasespace::animation {
namespace {

/// Where frames go, one at a time.
class FrameSink {
  public:
    virtual ~FrameSink() = default;
    virtual void add(const io::Image& frame, std::int64_t k) = 0;
    /// add() of a frame the caller is done with: `frame` may be swapped for another image (of
    /// any size and content) that the caller renders its next frame into.
    virtual void add_recycling(io::Image& frame, std::int64_t k) { add(frame, k); }
    /// Completes the output; a sink destroyed before finish() leaves no partial file.
    virtual void finish() = 0;
};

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
        // Opaque frames (every theme but "transparent") are stored as RGB: a quarter less to
        // deflate, the same pixels decoded; a frame with any alpha below 255 stays RGBA.
        io::write_png(folder_ / frame_name(k, frames_), frame, {.rgb_when_opaque = true});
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
    VideoFrames(const std::filesystem::path& path, double fps, bool webm)
        : path_(path), fps_(fps), webm_(webm) {
        check_ffmpeg();  // before anything is simulated or rendered
    }
    void add(const io::Image& frame, std::int64_t) override {
        if (!encoder_) {
            encoder_ = std::make_unique<VideoEncoder>(path_, frame.width(), frame.height(), fps_,
                                                      webm_ ? VideoCodec::vp9 : VideoCodec::h264);
        }
        encoder_->add_frame(frame);
    }
    void finish() override {
        if (encoder_) encoder_->finish();
    }

  private:
    std::filesystem::path path_;
    double fps_;
    bool webm_;
    std::unique_ptr<VideoEncoder> encoder_;
};

/// Runs another sink's add() on worker threads, so that PNG or GIF encoding overlaps the
/// rendering of the next frames. With one worker the frames are handed over in order (a GIF);
/// with more (PNG frames, whose add() is thread-safe and writes one file per frame) they are
/// encoded concurrently. At most workers + 1 frames wait; the output is the same as without
/// it. An error of a worker is thrown by the next add() or finish(); destroying the sink
/// waits for the frames in progress (each then whole or absent) and drops those waiting.
/// Given the frame size, each worker first makes two frame buffers for add_recycling() to hand
/// out, while the renderer is still starting up (the first frames then allocate and
/// page-fault nothing on the rendering thread).
class PipelinedFrames final : public FrameSink {
  public:
    explicit PipelinedFrames(std::unique_ptr<FrameSink> sink, int workers = 1, int width = 0,
                             int height = 0)
        : sink_(std::move(sink)) {
        for (int w = 0; w < std::max(1, workers); ++w) {
            workers_.emplace_back([this, width, height] {
                prepare_spares(width, height);
                work();
            });
        }
    }
    ~PipelinedFrames() override { stop(); }

    void add(const io::Image& frame, std::int64_t k) override {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return queue_.size() <= workers_.size() || error_; });
        rethrow();
        io::Image copy;
        if (!spare_.empty()) copy = std::move(spare_.back()), spare_.pop_back();
        if (copy.width() != frame.width() || copy.height() != frame.height())
            copy = frame;
        else
            std::copy(frame.bytes().begin(), frame.bytes().end(), copy.bytes().begin());
        queue_.emplace_back(std::move(copy), k);
        changed_.notify_all();
    }
    /// As add(), without the copy: the frame is queued and `frame` gets a spare image back.
    void add_recycling(io::Image& frame, std::int64_t k) override {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return queue_.size() <= workers_.size() || error_; });
        rethrow();
        io::Image next;
        if (!spare_.empty()) next = std::move(spare_.back()), spare_.pop_back();
        queue_.emplace_back(std::move(frame), k);
        frame = std::move(next);
        changed_.notify_all();
    }
    void finish() override {
        {
            std::unique_lock lock(mutex_);
            changed_.wait(lock, [&] { return (queue_.empty() && busy_ == 0) || error_; });
            rethrow();
        }
        stop();
        sink_->finish();
    }

  private:
    void rethrow() {
        if (error_) std::rethrow_exception(error_);
    }
    void stop() {
        {
            std::lock_guard lock(mutex_);
            done_ = true;
            changed_.notify_all();
        }
        for (std::thread& w : workers_)
            if (w.joinable()) w.join();
    }
    void prepare_spares(int width, int height) {
        if (width <= 0 || height <= 0) return;
        for (int i = 0; i < 2; ++i) {
            io::Image spare(width, height);  // zero-filled: its pages are touched here
            std::lock_guard lock(mutex_);
            if (done_) return;
            spare_.push_back(std::move(spare));
        }
    }
    void work() {
        std::unique_lock lock(mutex_);
        for (;;) {
            changed_.wait(lock, [&] { return !queue_.empty() || done_; });
            if (queue_.empty() || error_ || done_) return;  // done_: finished, or dropped
            auto [frame, k] = std::move(queue_.front());
            queue_.pop_front();
            ++busy_;
            lock.unlock();
            std::exception_ptr error;
            try {
                sink_->add(frame, k);
            } catch (...) {
                error = std::current_exception();
            }
            lock.lock();
            --busy_;
            spare_.push_back(std::move(frame));
            if (error) error_ = error;
            changed_.notify_all();
            if (error_) return;
        }
    }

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

/// Renders an animation's frames with the pixels SceneRenderer::render gives each, keeping the
/// finished pieces of growing orbits (plot::Series::chunk) in a canvas layer so that they are
/// drawn once: a frame draws only the newest pieces, its markers, labels and frames.
class FrameRenderer {
  public:
    FrameRenderer(figure::SceneRenderer& renderer, const scene::Scene& s)
        : renderer_(renderer), scene_(s), theme_(figure::scene_theme(s)) {}

    /// Renders the frame of `runs` into `image`; without an image only brings the layer up to
    /// that frame (a shard's frames before its first: the layer then holds what a full run's
    /// holds, and the samples behind it can go).
    void render(const std::vector<sim::BatchRun>& runs, io::Image* image) {
        const figure::SceneFigure fig = figure::build_scene_figure(scene_, runs);
        render::Canvas& canvas = renderer_.canvas_for(scene_);
        const int w = scene_.figure.width, h = scene_.figure.height;
        bool pieces = false;
        for (const plot::Panel& p : fig.figure.panels)
            for (const plot::Series& ser : p.series) pieces |= ser.chunk >= 0;
        if (!pieces) {
            if (image == nullptr) return;
            plot::draw_figure(fig.figure, theme_, canvas, w, h);
            canvas.render_into(*image);
            return;
        }
        const int done = fig.finished_pieces;
        // the layer holds the under pass and the finished pieces, if the under pass is the same
        plot::draw_figure(fig.figure, theme_, canvas, w, h, {true, 0, 0, false});
        const std::uint64_t under = canvas.draws_hash();
        if (layer_pieces_ < 0 || !canvas.has_layer() || under != under_hash_ ||
            done < layer_pieces_) {
            for (const sim::BatchRun& r : runs) {
                if (r.first_kept > 0) {
                    // samples_needed_from() let the recording drop pieces the layer holds
                    throw Error(
                        "animate: internal error: the layer of finished orbit pieces "
                        "must be redrawn but their samples were dropped");
                }
            }
            plot::draw_figure(fig.figure, theme_, canvas, w, h, {true, 0, done, false});
            canvas.draw();
            canvas.save_layer();
            under_hash_ = under, layer_pieces_ = done;
        } else if (done > layer_pieces_) {
            plot::draw_figure(fig.figure, theme_, canvas, w, h,
                              {false, layer_pieces_, done, false});
            canvas.draw_over_layer();
            canvas.save_layer();
            layer_pieces_ = done;
        }
        if (image == nullptr) return;
        plot::draw_figure(fig.figure, theme_, canvas, w, h, {false, done, 1 << 30, true});
        canvas.draw_over_layer();
        canvas.read_into(*image);
    }

    /// Per run of `runs` (those just rendered), the first sample a later frame reads.
    std::vector<std::size_t> samples_needed(const std::vector<sim::BatchRun>& runs) const {
        return figure::samples_needed_from(scene_, runs, layer_pieces_);
    }

  private:
    figure::SceneRenderer& renderer_;
    const scene::Scene& scene_;
    plot::Theme theme_;
    std::uint64_t under_hash_ = 0;
    int layer_pieces_ = -1;  ///< finished pieces in the layer; -1 = no layer yet
};

std::string seconds_text(double s) {
    char buf[32];
    if (s >= 60) {
        std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s) / 60,
                      static_cast<int>(s) % 60);
    } else {
        std::snprintf(buf, sizeof buf, "%.0fs", s);
    }
    return buf;
}

/// PNG encoders for frames: one per core, at most 4 (beyond that the rendering thread is the
/// bottleneck), at least 2 so that encoding never waits for one slow file write.
int png_workers() {
    return std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 2, 4);
}

/// The sink of `params.format`; `size` (width, height), when known, lets it prepare frame
/// buffers of that size.
std::unique_ptr<FrameSink> make_sink(const AnimateParams& params, double fps, std::int64_t frames,
                                     std::array<int, 2> size = {0, 0}) {
    switch (params.format) {
        case AnimationFormat::frames:
            return std::make_unique<PipelinedFrames>(
                std::make_unique<PngFrames>(params.output, frames), png_workers(), size[0],
                size[1]);
        case AnimationFormat::gif:
            return std::make_unique<PipelinedFrames>(
                std::make_unique<GifFrames>(params.output, fps, params.loop), 1, size[0], size[1]);
        case AnimationFormat::mp4:
        case AnimationFormat::webm:
            break;
    }
    return std::make_unique<VideoFrames>(params.output, fps,
                                         params.format == AnimationFormat::webm);
}

[[noreturn]] void throw_stopped(int sig, const std::filesystem::path& output) {
    throw Error(std::string("interrupted by ") + (sig == SIGTERM ? "SIGTERM" : "SIGINT") + "; " +
                    output.string() + " was not written",
                128 + sig);
}

}  // namespace

std::vector<std::filesystem::path> frame_files(const std::filesystem::path& folder) {
    std::vector<std::pair<long long, std::filesystem::path>> found;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(folder, ec)) {
        const std::string name = e.path().filename().string();
        if (name.size() < 11 || name.rfind("frame_", 0) != 0 ||
            name.substr(name.size() - 4) != ".png")
            continue;
        const std::string digits = name.substr(6, name.size() - 10);
        if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos ||
            digits.size() > 18)
            continue;
        found.emplace_back(std::stoll(digits), e.path());
    }
    if (ec) throw InvalidInput("--from-frames " + folder.string() + ": " + ec.message());
    std::sort(found.begin(), found.end());
    for (std::size_t i = 0; i < found.size(); ++i) {
        if (found[i].first != static_cast<long long>(i) + found.front().first) {
            throw InvalidInput("--from-frames " + folder.string() + ": frame " +
                               std::to_string(static_cast<long long>(i) + found.front().first) +
                               " is missing (the frames must be numbered without gaps)");
        }
    }
    if (found.empty())
        throw InvalidInput("--from-frames " + folder.string() + ": no frame_NNNNN.png files");
    std::vector<std::filesystem::path> out;
    for (auto& [n, path] : found) out.push_back(std::move(path));
    return out;
}

std::int64_t assemble_frames(const std::filesystem::path& folder, double fps,
                             const AnimateParams& params) {
    if (params.format == AnimationFormat::frames)
        throw InvalidInput("--from-frames: the output must be a .gif, .mp4 or .webm");
    const std::vector<std::filesystem::path> files = frame_files(folder);
    const auto n = static_cast<std::int64_t>(files.size());
    std::unique_ptr<FrameSink> sink = make_sink(params, fps, n);
    for (std::int64_t k = 0; k < n; ++k) {
        sink->add(io::read_png(files[static_cast<std::size_t>(k)]), k);
        if (params.stop && *params.stop) throw_stopped(*params.stop, params.output);
    }
    sink->finish();
    return n;
}

double FramePlan::time(std::int64_t k) const {
    return std::min(static_cast<double>(k) / fps * time_scale, run_end);
}

FramePlan plan_frames(const scene::Scene& s) {
    const scene::Animation a = s.animation.value_or(scene::Animation{});
    FramePlan plan;
    plan.fps = a.fps;
    plan.time_scale = a.time_scale;
    for (const double dt : s.sim.dt) {
        plan.run_end =
            std::max(plan.run_end, static_cast<double>(scene::run_params(s, dt).steps) * dt);
    }
    if (a.frames) {
        plan.frames = *a.frames;
    } else if (a.duration) {
        plan.frames = std::max<std::int64_t>(1, std::llround(*a.duration * a.fps));
    } else {
        const double video = plan.run_end / a.time_scale * a.fps;
        plan.frames = static_cast<std::int64_t>(std::ceil(video - 1e-9)) + 1;
    }
    return plan;
}

scene::Scene animation_scene(scene::Scene s) {
    if (!s.animation) s.animation = scene::Animation{};
    const double end = plan_frames(s).run_end;
    for (scene::Panel& p : s.panels) {
        const bool in_time =
            p.kind == scene::PanelKind::energy || p.kind == scene::PanelKind::position;
        if (in_time && !p.x_limits && end > 0) p.x_limits = std::array<double, 2>{0, end};
    }
    return s;
}

AnimationFormat format_of(const std::filesystem::path& output) {
    const std::string ext = output.extension().string();
    if (ext == ".gif") return AnimationFormat::gif;
    if (ext == ".mp4") return AnimationFormat::mp4;
    if (ext == ".webm") return AnimationFormat::webm;
    return AnimationFormat::frames;
}

scene::Scene with_energy_limits(scene::Scene s) {
    const sim::Ensemble all = scene::make_ensemble(s);
    if (all.size() == 0) return s;
    // the time panels show the first spring only
    sim::Ensemble first;
    for (auto [to, from] :
         {std::pair{&first.q, &all.q}, std::pair{&first.v, &all.v}, std::pair{&first.m, &all.m},
          std::pair{&first.k, &all.k}, std::pair{&first.c, &all.c}})
        to->push_back(from->front());
    const double m = first.m[0], k = first.k[0];
    const double e0 = analysis::energy(m, k, first.q[0], first.v[0]);
    std::map<std::pair<std::string, double>, double> highest;  // per run: max E / E_0, <= 3
    const auto run_high = [&](const std::string& name, double dt) {
        const auto key = std::pair{name, dt};
        if (const auto it = highest.find(key); it != highest.end()) return it->second;
        sim::RunParams p = scene::run_params(s, dt);
        const std::int64_t total = p.steps;
        p.every = 1;
        const sim::SchemePtr scheme = sim::find_scheme(name);
        sim::Ensemble e = first;
        sim::Trajectory t;
        double hi = 0;
        for (std::int64_t done = 0; done < total && hi < 3;) {
            p.steps = std::min<std::int64_t>(4096, total - done);
            sim::run(*scheme, e, p, &t);
            for (std::size_t smp = 1; smp < t.samples(); ++smp) {
                const double y = analysis::energy(m, k, t.q(0, smp), t.v(0, smp)) / e0;
                if (std::isfinite(y)) hi = std::max(hi, std::min(y, 3.0));
            }
            done += p.steps;
        }
        return highest[key] = hi;
    };
    for (scene::Panel& p : s.panels) {
        if (p.kind != scene::PanelKind::energy || p.y_limits || p.log_y || !(e0 > 0)) continue;
        double hi = 1.05;
        for (const std::string& name : p.schemes.empty() ? s.sim.schemes : p.schemes)
            for (const double dt : p.dt.empty() ? s.sim.dt : p.dt)
                hi = std::max(hi, run_high(name, dt));
        p.y_limits = std::array<double, 2>{0, hi * 1.05};
    }
    return s;
}

StreamedRuns::StreamedRuns(const scene::Scene& s) {
    const sim::Ensemble initial = scene::make_ensemble(s);
    for (const std::string& name : s.sim.schemes) {
        for (const double dt : s.sim.dt) {
            Run r;
            r.params = scene::run_params(s, dt);
            r.at_mark = initial;
            r.nonfinite.assign(initial.size(), -1);
            sim::BatchRun b;
            b.spec = {sim::find_scheme(name), dt};
            b.final_state = initial;
            b.result.nonfinite_step = r.nonfinite;
            b.dropped_max_abs_q.assign(initial.size(), 0.0);
            b.trajectory.reset(initial.size(), 0, r.params.every, dt);
            r.capacity = 1;
            std::copy(initial.q.begin(), initial.q.end(), b.trajectory.q_row(0));
            std::copy(initial.v.begin(), initial.v.end(), b.trajectory.v_row(0));
            runs_.push_back(std::move(r));
            cut_.push_back(std::move(b));
        }
    }
}

namespace {

/// The trajectory row of sample `smp` of a run that holds sample 0 and the samples from
/// `first` on (first <= 1: every sample).
std::size_t row_of(std::size_t smp, std::size_t first) {
    return first <= 1 || smp == 0 ? smp : smp - first + 1;
}

/// Sizes `t` to `rows` rows keeping their values: a larger buffer (at least twice as large) is
/// allocated and the rows copied when it has fewer than `rows`. The sample steps are those of
/// `steps` steps when every sample is held (first <= 1), else only the row count is right.
void resize_rows(sim::Trajectory& t, std::size_t& capacity, std::size_t rows, std::size_t first,
                 std::int64_t steps, std::int64_t every, double dt) {
    const std::size_t n = t.springs();
    const auto fake = [&](std::size_t r) { return static_cast<std::int64_t>(r - 1) * every; };
    if (rows > capacity) {
        const std::size_t grown = std::max({rows, 2 * capacity, std::size_t{64}});
        sim::Trajectory bigger;
        bigger.reset(n, fake(grown), every, dt);
        const std::size_t keep = std::min(t.samples(), rows);
        std::copy_n(t.q_row(0), keep * t.stride(), bigger.q_row(0));
        std::copy_n(t.v_row(0), keep * t.stride(), bigger.v_row(0));
        t = std::move(bigger);
        capacity = grown;
    }
    t.reset(n, first <= 1 ? steps : fake(rows), every, dt);
}

}  // namespace

const std::vector<sim::BatchRun>& StreamedRuns::until(double t) {
    for (std::size_t i = 0; i < runs_.size(); ++i) {
        Run& r = runs_[i];
        sim::BatchRun& b = cut_[i];
        const std::int64_t every = r.params.every;
        const std::int64_t steps =
            std::clamp<std::int64_t>(std::llround(t / b.spec.dt), 0, r.params.steps);
        if (steps < r.steps) throw Error("StreamedRuns::until: time went backwards");
        const std::size_t n = r.at_mark.size();
        if (steps > r.steps) {
            // from the last multiple of `every` (its samples are absolute multiples too)
            sim::RunParams p = r.params;
            p.steps = steps - r.mark;
            sim::Ensemble e = r.at_mark;
            const sim::RunResult res = sim::run(*b.spec.scheme, e, p, &scratch_);
            for (std::size_t j = 0; j < n; ++j) {
                const std::int64_t st = res.nonfinite_step[j];
                if (st >= 0 && r.nonfinite[j] < 0) r.nonfinite[j] = r.mark + st;
            }
            const auto samples =
                static_cast<std::size_t>(steps / every + 1 + (steps % every != 0 ? 1 : 0));
            const std::size_t first = b.first_kept;
            resize_rows(b.trajectory, r.capacity, row_of(samples - 1, first) + 1, first, steps,
                        every, b.spec.dt);
            for (std::size_t smp = 1; smp < scratch_.samples(); ++smp) {
                const std::size_t row = row_of(
                    static_cast<std::size_t>((r.mark + scratch_.step(smp) + every - 1) / every),
                    first);
                std::copy_n(scratch_.q_row(smp), n, b.trajectory.q_row(row));
                std::copy_n(scratch_.v_row(smp), n, b.trajectory.v_row(row));
            }
            r.steps = steps;
            b.last_step = steps;
            const std::int64_t mark = steps / every * every;
            if (mark != r.mark) {
                const std::size_t row = row_of(static_cast<std::size_t>(mark / every), first);
                std::copy_n(b.trajectory.q_row(row), n, r.at_mark.q.begin());
                std::copy_n(b.trajectory.v_row(row), n, r.at_mark.v.begin());
                r.mark = mark;
            }
            const std::size_t end = b.trajectory.samples() - 1;
            std::copy_n(b.trajectory.q_row(end), n, b.final_state.q.begin());
            std::copy_n(b.trajectory.v_row(end), n, b.final_state.v.begin());
            b.result.nonfinite_step = r.nonfinite;
        }
    }
    return cut_;
}

void StreamedRuns::release(const std::vector<std::size_t>& first_needed) {
    for (std::size_t i = 0; i < runs_.size() && i < first_needed.size(); ++i) {
        Run& r = runs_[i];
        sim::BatchRun& b = cut_[i];
        const std::size_t first = std::max<std::size_t>(b.first_kept, 1);
        const std::size_t rows = b.trajectory.samples();
        const std::size_t samples = first + rows - 1;
        const std::size_t need = std::min(first_needed[i], samples - 1);
        // rows go once as many can go as stay: each row is moved O(1) times on average, and
        // the recording holds at most about twice what the frames read
        if (need <= first || need - first < samples - need) continue;
        const std::size_t n = r.at_mark.size(), stride = b.trajectory.stride();
        const std::size_t from = row_of(need, first);
        for (std::size_t row = 1; row < from; ++row)
            for (std::size_t j = 0; j < n; ++j) {
                const double x = b.trajectory.q_row(row)[j];
                if (std::isfinite(x))
                    b.dropped_max_abs_q[j] = std::max(b.dropped_max_abs_q[j], std::abs(x));
            }
        std::copy(b.trajectory.q_row(from), b.trajectory.q_row(0) + rows * stride,
                  b.trajectory.q_row(1));
        std::copy(b.trajectory.v_row(from), b.trajectory.v_row(0) + rows * stride,
                  b.trajectory.v_row(1));
        b.first_kept = need;
        resize_rows(b.trajectory, r.capacity, rows - (from - 1), need, r.steps, r.params.every,
                    b.spec.dt);
    }
}

std::size_t StreamedRuns::recorded_bytes() const {
    std::size_t bytes = 0;
    for (const sim::BatchRun& b : cut_)
        bytes += b.trajectory.samples() * b.trajectory.stride() * 2 * sizeof(double);
    return bytes;
}

std::string frame_name(std::int64_t k, std::int64_t frames) {
    const std::size_t digits = std::max<std::size_t>(5, std::to_string(frames).size());
    std::string number = std::to_string(k + 1);
    if (number.size() < digits) number.insert(0, digits - number.size(), '0');
    return "frame_" + number + ".png";
}

std::int64_t animate_scene(figure::SceneRenderer& renderer, const scene::Scene& scene,
                           const AnimateParams& params) {
    const scene::Scene s = with_energy_limits(scene);
    const FramePlan plan = plan_frames(s);
    const std::int64_t first = params.first;
    const std::int64_t last = params.last < 0 ? plan.frames - 1 : params.last;
    if (first < 0 || last >= plan.frames || first > last) {
        throw InvalidInput("--frames: frames " + std::to_string(first + 1) + ":" +
                           std::to_string(last + 1) +
                           " are not within the animation's 1:" + std::to_string(plan.frames));
    }
    std::unique_ptr<FrameSink> sink =
        make_sink(params, plan.fps, plan.frames, {s.figure.width, s.figure.height});
    const auto stopped = [&] {
        if (params.stop && *params.stop) {
            const int sig = *params.stop;
            throw Error(std::string("interrupted by ") + (sig == SIGTERM ? "SIGTERM" : "SIGINT") +
                            "; " + params.output.string() + " was not written",
                        128 + sig);
        }
    };
    StreamedRuns runs(s);
    stopped();
    const std::int64_t total = last - first + 1;
    FrameRenderer frames(renderer, s);
    // a shard goes through the frames before its first as a full run does, without drawing
    // them: its memory is then that of a full run (flat), not the whole history up to `first`
    for (std::int64_t k = 0; k < first; ++k) {
        const std::vector<sim::BatchRun>& cut = runs.until(plan.time(k));
        frames.render(cut, nullptr);
        runs.release(frames.samples_needed(cut));
        stopped();
    }
    const auto start = std::chrono::steady_clock::now();
    io::Image image;
    for (std::int64_t k = first; k <= last; ++k) {
        const std::vector<sim::BatchRun>& cut = runs.until(plan.time(k));
        frames.render(cut, &image);
        runs.release(frames.samples_needed(cut));  // memory flat in the length of the run
        sink->add_recycling(image, k);  // `image` may now be another (spare) frame buffer
        stopped();
        if (params.progress) {
            const std::int64_t done = k - first + 1;
            const double secs =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            const double rate = secs > 0 ? static_cast<double>(done) / secs : 0;
            const int width = 30;
            const auto filled = static_cast<int>(width * done / total);
            std::string bar(static_cast<std::size_t>(filled), '#');
            bar.resize(width, '.');
            std::fprintf(
                stderr, "\r[%s] %lld/%lld frames  %.1f fps  %s left ", bar.c_str(),
                static_cast<long long>(done), static_cast<long long>(total), rate,
                seconds_text(rate > 0 ? static_cast<double>(total - done) / rate : 0).c_str());
            if (done == total) std::fputc('\n', stderr);
        }
    }
    sink->finish();
    return total;
}

}  // namespace phasespace::animation

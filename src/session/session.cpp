#include "session/session.h"
#include "core/text.h"

#include <malloc.h>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <span>

#include "analysis/energy.h"
#include "analysis/step_matrix.h"
#include "animation/animate.h"
#include "core/error.h"
#include "core/format.h"
#include "figure/density_stream.h"
#include "figure/runs.h"
#include "io/atomic_file.h"
#include "io/png.h"
#include "render/vector.h"
#include "toml/text.h"

namespace phasespace::session {
namespace {

constexpr double kMaxSteps = 1e15;  ///< as scene files allow
constexpr std::string_view kCheckSource = "<session>";

/// `message` with its leading `label` (the override it was given as) replaced by `command`,
/// or `command` put in front.
std::string relabel(const std::string& message, const std::string& label,
                    std::string_view command) {
    if (command.empty()) return message;
    if (message.starts_with(label)) return std::string(command) + message.substr(label.size());
    return std::string(command) + ": " + message;
}

/// A message of parse_scene about the generated text <session>: its location means nothing to
/// the user, so it goes.
std::string without_check_location(const std::string& message) {
    if (!message.starts_with(kCheckSource)) return message;
    std::size_t at = kCheckSource.size();
    while (at < message.size() &&
           (message[at] == ':' || std::isdigit(static_cast<unsigned char>(message[at]))))
        ++at;
    while (at < message.size() && message[at] == ' ') ++at;
    return message.substr(at);
}

std::string named(std::string_view command, std::string_view fallback) {
    return std::string(command.empty() ? fallback : command);
}

std::string dt_list(const std::vector<double>& dts) {
    std::string out;
    for (const double dt : dts) out += (out.empty() ? "" : ", ") + format_number(dt);
    return out;
}

}  // namespace

Session::Session(std::string scene_text, std::filesystem::path source, SessionOptions options)
    : text_(std::move(scene_text)),
      source_(std::move(source)),
      options_(std::move(options)),
      overrides_(options_.overrides),
      base_(scene::parse_scene(text_, source_, overrides_)),
      clock_(clock_of(base_)),
      current_(with_clock(base_, clock_, "")),
      renderer_(options_.backend, options_.render) {
    refresh_preview();
}

Session::Clock Session::clock_of(const scene::Scene& base) {
    Clock c;
    c.in_time = base.sim.duration.has_value();
    c.t = base.sim.duration.value_or(0);
    c.steps = base.sim.steps;
    return c;
}

scene::Scene Session::with_clock(const scene::Scene& base, const Clock& clock,
                                 std::string_view command) {
    scene::Scene s = base;
    if (clock.in_time && clock.t > 0) {
        s.sim.duration = clock.t;
    } else {
        s.sim.duration.reset();
        s.sim.steps = clock.in_time ? 0 : clock.steps;
    }
    if (s == base) return s;
    // The run length checked as a scene file's would be (steps, memory budget).
    try {
        scene::parse_scene(scene::to_toml(s), std::filesystem::path(kCheckSource));
    } catch (const InvalidInput& e) {
        throw InvalidInput(named(command, "scene") + ": " + without_check_location(e.what()));
    }
    return s;
}

void Session::commit(scene::Scene base, Clock clock, std::string_view command) {
    scene::Scene current = with_clock(base, clock, command);
    base_ = std::move(base);
    clock_ = clock;
    still_.reset();  // its stream refers to current_
    current_ = std::move(current);
    runs_valid_ = false;
    image_.reset();
    refresh_preview();
}

void Session::set(std::string_view key, std::string_view value, std::string_view command) {
    const std::string k(trim(key));
    const std::string text = k + "=" + std::string(trim(value));
    std::vector<std::string> next = overrides_;
    // The same key twice in a row: the later value replaces the earlier one (as it would when
    // applied), which keeps a session that sets sim.dt a thousand times from growing.
    if (!next.empty() && next.back().starts_with(k + "=")) {
        next.back() = text;
    } else {
        next.push_back(text);
    }
    scene::Scene base;
    try {
        base = scene::parse_scene(text_, source_, next);
    } catch (const InvalidInput& e) {
        throw InvalidInput(relabel(e.what(), "--set " + text, command));
    }
    const bool run_length = k == "sim.duration" || k == "sim.steps" ||
                            base.sim.duration != base_.sim.duration ||
                            base.sim.steps != base_.sim.steps;
    commit(base, run_length ? clock_of(base) : clock_, command);
    overrides_ = std::move(next);
}

void Session::set_schemes(std::string_view names, std::string_view command) {
    set("sim.schemes", tomlio::toml_string(trim(names)), command);
}

void Session::step(std::int64_t n, std::string_view command) {
    const std::string cmd = named(command, "step");
    if (n < 0) throw InvalidInput(cmd + ": expected a number of steps >= 0");
    Clock c = clock_;
    if (c.in_time) {
        if (base_.sim.dt.size() != 1) {
            throw InvalidInput(cmd + ": sim.dt has " + std::to_string(base_.sim.dt.size()) +
                               " values (" + dt_list(base_.sim.dt) +
                               "), so a step is a different time for each run; use run T");
        }
        const double dt = base_.sim.dt.front();
        const double now = c.t > 0 ? static_cast<double>(std::llround(c.t / dt)) : 0;
        if (now + static_cast<double>(n) > kMaxSteps) {
            throw InvalidInput(cmd + ": " + format_number(now + static_cast<double>(n)) +
                               " steps is too many (at most 1e15)");
        }
        c.t = (now + static_cast<double>(n)) * dt;
    } else {
        if (static_cast<double>(c.steps) + static_cast<double>(n) > kMaxSteps) {
            throw InvalidInput(
                cmd + ": " + format_number(static_cast<double>(c.steps) + static_cast<double>(n)) +
                " steps is too many (at most 1e15)");
        }
        c.steps += n;
    }
    commit(base_, c, cmd);
}

void Session::run(double seconds, std::string_view command) {
    const std::string cmd = named(command, "run");
    if (!std::isfinite(seconds) || seconds < 0) {
        throw InvalidInput(cmd + ": expected a simulated time >= 0 [s], got " +
                           format_number(seconds));
    }
    Clock c = clock_;
    if (c.in_time) {
        c.t += seconds;
    } else {
        if (base_.sim.dt.size() != 1) {
            throw InvalidInput(cmd + ": the scene counts sim.steps and sim.dt has " +
                               std::to_string(base_.sim.dt.size()) + " values (" +
                               dt_list(base_.sim.dt) +
                               "), so T is a different step count for each run; set "
                               "sim.duration first, or use step N");
        }
        const double n = seconds / base_.sim.dt.front();
        if (static_cast<double>(c.steps) + n > kMaxSteps) {
            throw InvalidInput(cmd + ": " + format_number(static_cast<double>(c.steps) + n) +
                               " steps is too many (at most 1e15)");
        }
        c.steps += std::llround(n);
    }
    commit(base_, c, cmd);
}

void Session::reset() {
    Clock c = clock_;
    c.t = 0;
    c.steps = 0;
    commit(base_, c, "reset");
}

const std::vector<sim::BatchRun>& Session::runs() {
    if (runs_valid_) return still_ ? still_->stream->runs() : runs_;
    still_.reset();
    if (figure::density_streams(current_)) {
        // only density panels read the runs: streamed, as `render` draws it (no trajectory)
        render::Canvas& canvas = renderer_.canvas_for(current_);
        figure::StreamOptions o;
        o.stop = options_.stop;
        o.undone = "the runs were not stepped to the clock";
        still_ = figure::stream_still(current_, canvas.font(), canvas.scale(), std::move(o));
        runs_valid_ = true;
        return still_->stream->runs();
    }
    // into the previous runs, whose trajectory buffers are kept when they are large enough
    figure::simulate_scene(current_, runs_);
    runs_valid_ = true;
    return runs_;
}

const io::Image& Session::image() {
    if (!image_) {
        const std::vector<sim::BatchRun>& r = runs();
        image_ = still_ ? renderer_.render_figure(current_, still_->figure.figure)
                        : renderer_.render(current_, r);
    }
    return *image_;
}

void Session::refresh_preview() {
    if (options_.preview.empty()) return;
    io::write_png(options_.preview, image());
}

std::filesystem::path Session::render(const std::filesystem::path& path) {
    const std::filesystem::path dest =
        figure::output_path(current_, path.empty() ? std::filesystem::path("output") : path, true);
    const scene::Format format = figure::output_format(current_, dest);
    if (format != scene::Format::png) {
        render::VectorDocument document(figure::vector_params(format));
        if (figure::density_streams(current_))
            renderer_.render_page(current_, document);  // streamed again, for the recorder's font
        else
            renderer_.render_page(current_, runs(), document);
        const std::string bytes = document.finish();
        io::write_file_atomic(dest, std::as_bytes(std::span(bytes.data(), bytes.size())));
        return dest;
    }
    io::write_png(dest, image());
    return dest;
}

std::int64_t Session::animate(const std::filesystem::path& path) {
    if (path.empty())
        throw InvalidInput(
            "animate: expected an output path (.gif, .mp4, .webm "
            "or a folder of frames)");
    animation::AnimateParams p;
    p.output = path;
    p.format = animation::format_of(path);
    p.progress = options_.progress;
    p.stop = options_.stop;
    return animation::animate_scene(renderer_, animation::animation_scene(current_), p);
}

void Session::save(const std::filesystem::path& path) const {
    if (path.empty()) throw InvalidInput("save: expected a scene file path");
    const std::string origin = source_.string();
    const bool printable = std::none_of(origin.begin(), origin.end(), [](char ch) {
        return static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f;
    });
    std::string text = "# Saved by phasespace interactive";
    if (printable) text += " from " + origin;
    text += "\n";
    text += scene::to_toml(current_);
    // saving the edited scene over the file it came from is what an editor does
    io::write_file_atomic(path,
                          std::span(reinterpret_cast<const std::byte*>(text.data()), text.size()),
                          io::InputReplace::allowed);
}

std::vector<RunStatus> Session::status() {
    std::vector<RunStatus> out;
    for (const sim::BatchRun& r : runs()) {
        RunStatus s;
        s.scheme = r.spec.scheme->info().name;
        s.dt = r.spec.dt;
        s.step = scene::run_params(current_, s.dt).steps;
        s.t = static_cast<double>(s.step) * s.dt;
        const sim::Ensemble& e = r.final_state;
        const double m = e.m[0], k = e.k[0], c = e.c[0];
        s.q = e.q[0];
        s.v = e.v[0];
        s.energy = analysis::energy(m, k, s.q, s.v);
        // a streamed run's initial states are kept apart (it has no trajectory)
        const double q0 = r.initial ? r.initial->q[0] : r.trajectory.q(0, 0);
        const double v0 = r.initial ? r.initial->v[0] : r.trajectory.v(0, 0);
        s.energy0 = analysis::energy(m, k, q0, v0);
        s.drift = s.energy0 != 0 ? s.energy / s.energy0 - 1 : s.energy - s.energy0;
        const analysis::StepAnalysis a = analysis::analyse_step(*r.spec.scheme, s.dt, m, k, c);
        s.det = a.determinant;
        s.spectral_radius = a.spectral_radius;
        s.verdict = analysis::verdict_name(a.verdict);
        s.springs = e.size();
        s.diverged = r.result.diverged();
        out.push_back(std::move(s));
    }
    return out;
}

std::vector<std::string> Session::keys() const {
    std::vector<std::string> out;
    const std::string text = scene::to_toml(current_);
    std::string prefix;
    int panels = 0;
    std::size_t start = 0;
    while (start < text.size()) {
        std::size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        const std::string_view line(text.data() + start, end - start);
        if (line == "[[panel]]") {
            prefix = "panel[" + std::to_string(panels++) + "].";
        } else if (line.starts_with("[")) {
            prefix = std::string(line.substr(1, line.size() - 2)) + ".";
        } else if (const std::size_t eq = line.find(" = "); eq != std::string_view::npos) {
            out.push_back(prefix + std::string(line.substr(0, eq)));
        }
        start = end + 1;
    }
    for (const char* key : {"sim.duration", "sim.steps"}) {
        if (std::find(out.begin(), out.end(), key) == out.end()) out.emplace_back(key);
    }
    return out;
}

void keep_freed_memory() {
    mallopt(M_MMAP_THRESHOLD, 256 << 20);  // buffers up to 256 MB come from the heap...
    mallopt(M_TRIM_THRESHOLD, 1 << 30);    // ...which keeps up to 1 GB of freed memory
}

}  // namespace phasespace::session

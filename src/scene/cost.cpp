#include "scene/cost.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/format.h"
#include "core/message.h"
#include "core/text.h"
#include "scene/parse_impl.h"
#include "sim/ensemble.h"
#include "sim/run.h"
#include "sim/trajectory.h"

namespace phasespace::scene {
namespace {

// The memory model, calibrated against the peak RSS of `phasespace render` on llvmpipe
// (tests/app/budget_test.cpp keeps it an upper bound): bytes per ...
/// orbit point drawn: the points of one panel are built (vertices, CPU line path) while the
/// panel is drawn, 96 bytes each at most (measured: 77 for a 10 M-point panel); every point of
/// every panel keeps 4 more (the plot's series)
constexpr double kBytesPerPanelPoint = 96, kBytesPerDrawnPoint = 4;
/// The threads a density panel's histograms are counted for, at most (a core each here).
constexpr double kDensityThreads = 2;
constexpr double kBytesPerSeries = 49152;  ///< drawn run: series, legend entry (measured 35 K)
constexpr double kBytesPerPanel = 131072;  ///< panel: axes, ticks, text layouts (measured 44 K)
/// output pixel: the canvas's colour and MSAA buffers, the read-back image and the PNG
/// encoder's raw rows (4 bytes each); per MSAA sample 8 bytes more
constexpr double kBytesPerPixel = 24, kBytesPerSamplePixel = 8;
/// frames an animation holds at once (the pipelined encoders' queue and spare buffers)
constexpr double kFramesHeld = 12;

/// The bytes of a PNG of `w` x `h` RGBA at most: raw rows, deflate's stored-block overhead,
/// chunks.
double png_bound(double w, double h) { return (w * 4 + 1) * h * 1.001 + 4096; }

/// At most 40 bytes of `text`, for a message.
std::string excerpt(const std::string& text) {
    return text.size() <= 40 ? one_line(text) : one_line(text.substr(0, 40)) + "...";
}

double springs_of(const Scene& s) {
    return detail::state_count(s.initial) * s.model.combinations();
}

}  // namespace

std::int64_t animation_frames(const Scene& s) {
    const Animation a = s.animation.value_or(Animation{});
    if (a.frames) return *a.frames;
    if (a.duration) return std::max<std::int64_t>(1, std::llround(*a.duration * a.fps));
    double run_end = 0;
    for (const double dt : s.sim.dt)
        run_end = std::max(run_end, static_cast<double>(run_params(s, dt).steps) * dt);
    const double video = run_end / a.time_scale * a.fps;
    return static_cast<std::int64_t>(std::ceil(video - 1e-9)) + 1;
}

Cost estimate_cost(const Scene& s, Request request) {
    Cost c;
    const double springs = springs_of(s);
    const auto samples_at = [&](double dt) {
        const sim::RunParams p = run_params(s, dt);
        return static_cast<double>(sim::Trajectory::sample_count(p.steps, p.every));
    };
    const double schemes = static_cast<double>(s.sim.schemes.size());
    double trajectories = 0;
    // animate's energy pre-pass (animation::with_energy_limits): the runs of spring 0 once more,
    // for energy panels without fixed or log limits
    const bool energy_pass =
        request != Request::still && std::any_of(s.panels.begin(), s.panels.end(), [](auto& p) {
            return p.kind == PanelKind::energy && !p.y_limits && !p.log_y;
        });
    for (const double dt : s.sim.dt) {
        const double steps = static_cast<double>(run_params(s, dt).steps);
        c.run_steps += schemes * springs * steps;
        c.samples += schemes * springs * samples_at(dt);
        trajectories +=
            schemes * (sim::Trajectory::bytes(springs, samples_at(dt)) + 8 * samples_at(dt));
        if (energy_pass) c.energy_steps += schemes * steps;  // one spring
    }
    std::vector<Panel> panels = s.panels;
    if (panels.empty()) {
        Panel p;
        p.repeat = Repeat::scheme;
        panels.push_back(p);
    }
    double series = 0, heaviest = 0;
    for (std::size_t index = 0; index < panels.size(); ++index) {
        const Panel& p = panels[index];
        const double ns =
            static_cast<double>(p.schemes.empty() ? s.sim.schemes.size() : p.schemes.size());
        const std::vector<double>& dts = p.dt.empty() ? s.sim.dt : p.dt;
        const double nd = static_cast<double>(dts.size());
        const bool per_scheme = p.repeat == Repeat::scheme || p.repeat == Repeat::scheme_dt;
        const bool per_dt = p.repeat == Repeat::dt || p.repeat == Repeat::scheme_dt;
        c.panels += (per_scheme ? ns : 1) * (per_dt ? nd : 1);
        if (p.kind == PanelKind::convergence) {
            double sweep = 0;  // the steps of analysis::error_sweep, one spring
            for (int i = 0; i < p.convergence_points; ++i) {
                const double dt = p.convergence_dt[1] *
                                  std::pow(p.convergence_dt[0] / p.convergence_dt[1],
                                           static_cast<double>(i) / (p.convergence_points - 1));
                sweep += std::max(1.0, std::round(p.convergence_duration / dt));
            }
            c.convergence_steps += sweep * ns * (per_dt ? nd : 1);
            if (sweep * ns * (per_dt ? nd : 1) > heaviest && !s.panels.empty()) {
                heaviest = sweep * ns * (per_dt ? nd : 1);
                c.heaviest_convergence = static_cast<int>(index);
            }
            series += ns * (per_dt ? nd : 1);
        } else if (p.kind != PanelKind::stability) {
            double all = 0, largest = 0;  // points of every run the spec draws, of one dt's run
            for (const double dt : dts) {
                all += ns * springs * samples_at(dt);
                largest = std::max(largest, springs * samples_at(dt));
            }
            c.drawn_points += all;
            // the points of the largest panel instance
            const double one =
                per_scheme ? (per_dt ? largest : all / ns) : (per_dt ? ns * largest : all);
            c.largest_panel_points = std::max(c.largest_panel_points, one);
            series += ns * nd;
        }
    }
    const double w = std::lround(s.figure.width * static_cast<double>(s.figure.scale));
    const double h = std::lround(s.figure.height * static_cast<double>(s.figure.scale));
    c.pixels = w * h;
    c.frames = request == Request::still ? 1 : animation_frames(s);
    const double runs = schemes * static_cast<double>(s.sim.dt.size());
    const bool animated = request != Request::still;
    // a windowed recording's buffers grow by doubling, and it keeps one more for a piece
    const double recorded =
        animated ? 2 * trajectories + trajectories / std::max(1.0, runs) : trajectories;
    const double image = c.pixels * (kBytesPerPixel + kBytesPerSamplePixel * s.figure.samples) +
                         (animated ? kFramesHeld * c.pixels * 4 : 0);
    c.memory_bytes = sim::ensemble_bytes(springs) * (runs + 2) + recorded +
                     c.largest_panel_points * kBytesPerPanelPoint +
                     c.drawn_points * kBytesPerDrawnPoint + series * kBytesPerSeries +
                     c.panels * kBytesPerPanel + image;
    if (streams_density(s)) {
        // no trajectory and no point per state (figure/density_stream.h): the runs' ensembles
        // and a nonfinite step per spring, and per density panel two histograms per thread
        c.samples = schemes * springs * static_cast<double>(s.sim.dt.size()) * 2;
        c.drawn_points = c.largest_panel_points = 0;
        c.memory_bytes = sim::ensemble_bytes(springs) * (runs + 2) + 8 * springs * runs +
                         c.panels * (kBytesPerPanel + 2 * kDensityThreads * 4 * c.pixels) +
                         series * kBytesPerSeries + image;
    }
    const double frames = static_cast<double>(c.frames);
    switch (request) {
        case Request::still:
            c.output_bytes = png_bound(w, h);
            break;
        case Request::frames:
            c.output_bytes = frames * png_bound(w, h);
            break;
        case Request::gif:  // LZW codes of at most 12 bits, each at least one pixel
            c.output_bytes = frames * (c.pixels * 1.5 + 2048) + 2048;
            break;
        case Request::video:  // a video is far smaller than its raw yuv420p frames
            c.output_bytes = frames * (w + 1) * (h + 1) * 1.5 + 65536;
            break;
    }
    return c;
}

void check_cost(const Scene& s, const Cost& c, const std::string& where) {
    core::name_request((where.empty() ? s.source.string() + ": " : where) + "a scene of about " +
                       format_bytes(c.memory_bytes) + " (" + format_count(c.samples) +
                       " samples kept, " + format_count(c.pixels) + " px" +
                       (c.frames > 1 ? " x " + std::to_string(c.frames) + " frames" : "") + ")");
    const double work = c.spring_steps();
    if (work > s.sim.work_budget) {
        std::string parts = "runs " + format_number(c.run_steps);
        if (c.convergence_steps > 0)
            parts += ", convergence panels " + format_number(c.convergence_steps);
        if (c.energy_steps > 0) parts += ", animation energy " + format_number(c.energy_steps);
        throw InvalidInput(where + "the scene takes " + format_number(work) + " spring-steps (" +
                           parts + "), over the work budget of " +
                           format_number(s.sim.work_budget) +
                           "; use fewer steps, springs, schemes or dt values, a larger "
                           "convergence_dt, or raise the budget (--budget work=N or "
                           "sim.work_budget)");
    }
    const double memory = static_cast<double>(s.sim.memory_budget);
    if (c.memory_bytes > memory) {
        throw InvalidInput(where + "the scene needs about " + format_bytes(c.memory_bytes) +
                           " of memory (" + format_count(c.samples) + " samples kept, " +
                           format_count(c.drawn_points) + " points drawn in " +
                           format_count(c.panels) + " panels, " + format_count(c.pixels) +
                           " px), over the memory budget of " + format_bytes(memory) +
                           "; record every n-th step (sim.every), use fewer runs, springs or "
                           "panels or a smaller figure, or raise the budget (--budget memory=SIZE "
                           "or sim.memory_budget)");
    }
    const double output = static_cast<double>(s.sim.output_budget);
    if (c.output_bytes > output) {
        throw InvalidInput(where + "the output may take up to " + format_bytes(c.output_bytes) +
                           " (" + std::to_string(c.frames) + " frame" + (c.frames == 1 ? "" : "s") +
                           " of " + format_count(c.pixels) + " px), over the output budget of " +
                           format_bytes(output) +
                           "; use fewer frames or a smaller figure, or raise the budget "
                           "(--budget output=SIZE or sim.output_budget)");
    }
}

void check_cost(const Scene& s, Request request) { check_cost(s, estimate_cost(s, request)); }

std::string budget_override(const std::string& value) {
    const std::size_t eq = value.find('=');
    const std::string key = eq == std::string::npos ? value : value.substr(0, eq);
    const std::string v = eq == std::string::npos ? "" : value.substr(eq + 1);
    const auto bad = [&](const std::string& what) {
        return InvalidInput("--budget " + excerpt(value) + ": " + what);
    };
    if (eq == std::string::npos || v.empty())
        throw bad("expected KEY=VALUE with KEY work, memory or output");
    if (key == "work") {
        double x = 0;
        std::size_t used = 0;
        try {
            x = std::stod(v, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != v.size() || !std::isfinite(x) || !(x > 0))
            throw bad("expected a positive number of spring-steps, such as 1e12");
        return "sim.work_budget=" + v;
    }
    if (key == "memory" || key == "output") {
        if (!parse_byte_size(v)) throw bad("expected a positive size such as \"512M\" or \"2G\"");
        return "sim." + key + "_budget=\"" + v + "\"";
    }
    throw bad("unknown budget " + excerpt(key) + " (known: work, memory, output)");
}

}  // namespace phasespace::scene

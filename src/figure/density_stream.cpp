#include "figure/density_stream.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"
#include "core/huge_pages.h"
#include "core/parallel.h"
#include "figure/panel.h"
#include "figure/scene_figure.h"

namespace phasespace::figure {

bool density_streams(const scene::Scene& s) { return scene::streams_density(s); }

/// One density panel: the runs it bins and its counts, one histogram per thread.
struct DensityStream::Panel {
    std::size_t figure_panel = 0;  ///< its index in the scene's figure
    bool time = false;             ///< density = "time"
    std::vector<std::size_t> runs;
    /// density = "time": the samples at multiples of `every` (and sample 0) so far
    std::optional<plot::DensityBins> marks;
    /// the runs' current states (density = "time": those not at a multiple of `every`)
    std::optional<plot::DensityBins> now;
    plot::DensityGrid scratch;
};

/// One run: how far it has stepped and what bins its states.
struct DensityStream::Run {
    SceneRun run;
    std::int64_t steps = 0;
    std::optional<sim::TileStepper> stepper;  ///< the linear law's; none under a general one
    std::vector<std::size_t> time_panels, now_panels;
};

namespace {

/// A copy of `e` whose columns are filled on huge pages where the kernel gives them
/// (core/huge_pages.h): a run's own ensemble, copied from the shared initial one.
sim::Ensemble copy_of(const sim::Ensemble& e) {
    sim::Ensemble out;
    out.reserve(e.size());
    out.q.assign(e.q.begin(), e.q.end()), out.v.assign(e.v.begin(), e.v.end());
    out.m.assign(e.m.begin(), e.m.end()), out.k.assign(e.k.begin(), e.k.end());
    out.c.assign(e.c.begin(), e.c.end());
    out.force = e.force;
    out.p = e.p;
    return out;
}

/// Calls visit(worker, first, q, v, count) for the springs of `e` in tiles, on up to `workers`
/// threads (each tile once).
void visit_columns(const sim::Ensemble& e, std::size_t workers, const sim::TileVisitor& visit) {
    const std::size_t n = e.size(), tiles = (n + sim::kTileSprings - 1) / sim::kTileSprings;
    if (tiles == 0) return;
    const std::size_t w = std::clamp<std::size_t>(workers, 1, tiles);
    core::parallel_for(w, static_cast<int>(w), [&](std::size_t worker) {
        for (std::size_t t = tiles * worker / w; t < tiles * (worker + 1) / w; ++t) {
            const std::size_t first = t * sim::kTileSprings;
            visit(worker, first, &e.q[first], &e.v[first], std::min(sim::kTileSprings, n - first));
        }
    });
}

}  // namespace

DensityStream::DensityStream(const scene::Scene& s, StreamOptions options)
    : scene_(s), options_(std::move(options)) {
    PHASESPACE_CHECK(density_streams(s));
    auto initial = std::make_shared<sim::Ensemble>(
        scene_ensemble(s, options_.first_spring, options_.end_spring));
    initial_ = initial;
    // sim::run's checks of the ensemble, once for every run (they share it); the scene's
    // validation checked its states, this the whole ensemble (every m, k and c)
    sim::validate(*initial);
    sim::check_initial_force(*initial);
    for (SceneRun& run : scene_runs(s)) {
        sim::validate(run.params);
        sim::BatchRun r;
        r.spec = run.spec;
        r.final_state = copy_of(*initial);
        std::vector<std::int64_t>& nonfinite = r.result.nonfinite_step;
        nonfinite.reserve(initial->size());
        core::advise_huge_pages(nonfinite.data(), initial->size() * sizeof(std::int64_t));
        nonfinite.assign(initial->size(), -1);  // sim::run's at step 0
        r.initial = initial_;
        workers_ =
            std::max(workers_, static_cast<std::size_t>(core::thread_count(run.params.threads)));
        runs_.push_back(std::move(r));
        run_state_.push_back(Run{
            .run = std::move(run), .steps = 0, .stepper = {}, .time_panels = {}, .now_panels = {}});
    }
    // runs_ no longer moves: the steppers hold its ensembles
    for (std::size_t j = 0; j < runs_.size(); ++j)
        if (!runs_[j].final_state.general_force())
            run_state_[j].stepper.emplace(*runs_[j].spec.scheme, runs_[j].final_state,
                                          run_state_[j].run.params.threads, options_.stop);
    const std::vector<PanelInstance> instances = expand_panels(s);
    for (std::size_t i = 0; i < instances.size(); ++i) {
        const PanelInstance& in = instances[i];
        if (in.spec.kind != scene::PanelKind::phase) continue;
        Panel p;
        p.figure_panel = i;
        p.time = in.spec.density_time;
        // as phase_panel's add_density goes through them
        for (const auto& sc : in.schemes)
            for (double dt : in.dts)
                if (const sim::BatchRun* r = find_run(runs_, sc, dt))
                    p.runs.push_back(static_cast<std::size_t>(r - runs_.data()));
        for (const std::size_t j : p.runs)
            (p.time ? run_state_[j].time_panels : run_state_[j].now_panels)
                .push_back(panels_.size());
        panels_.push_back(std::move(p));
    }
}

DensityStream::~DensityStream() = default;

void DensityStream::bin_for(const plot::FigureLayout& layout, float scale) {
    PHASESPACE_CHECK(!binned_);
    binned_ = true;
    for (Panel& p : panels_) {
        const plot::PanelGeometry& g = layout.panels.at(p.figure_panel);
        if (p.time) p.marks.emplace(g, scale, workers_);
        p.now.emplace(g, scale, workers_);
    }
    // sample 0 of the time densities
    for (std::size_t j = 0; j < runs_.size(); ++j) {
        const Run& rs = run_state_[j];
        if (rs.time_panels.empty()) continue;
        visit_columns(runs_[j].final_state, workers_,
                      [&](std::size_t worker, std::size_t, const double* q, const double* v,
                          std::size_t count) {
                          for (const std::size_t k : rs.time_panels)
                              panels_[k].marks->add(worker, q, v, count);
                      });
    }
}

void DensityStream::bin_for(const text::Font& font, float scale) {
    // the layout without the area overlay, whose hulls of every spring need not be found for
    // it: its fills and notes place no plot rectangle (a note only moves a legend, and the density
    // panels' legends are the portrait overlays', the same at every step); put_counts' grids
    // are checked against the panels' bins when drawn (plot::density_grid)
    scene::Scene bare = scene_;
    for (scene::Panel& p : bare.panels) std::erase(p.overlays, scene::Overlay::area);
    const SceneFigure start = build_scene_figure(bare, runs_);
    bin_for(plot::layout_figure(start.figure, scene_theme(scene_), font, scene_.figure.width,
                                scene_.figure.height),
            scale);
}

void DensityStream::step_to(std::size_t j, std::int64_t to) {
    Run& rs = run_state_[j];
    sim::BatchRun& b = runs_[j];
    if (rs.time_panels.empty() && rs.now_panels.empty()) return;  // no panel reads it
    const std::int64_t from = rs.steps, every = rs.run.params.every;
    PHASESPACE_CHECK(to >= from);  // DensityStream: time went backwards
    // the visits, in steps from `from`: the multiples of `every` a time density samples, and
    // the state at `to`
    std::vector<std::int64_t> at;
    if (!rs.time_panels.empty())
        for (std::int64_t m = (from / every + 1) * every; m <= to; m += every)
            at.push_back(m - from);
    if (at.empty() || at.back() != to - from) at.push_back(to - from);
    const bool tail = to % every != 0;  // the last sample of a run cut at `to`
    const sim::StepVisitor visit = [&](std::size_t worker, std::size_t visit_index, std::size_t,
                                       const double* q, const double* v, std::size_t count) {
        const std::int64_t step = from + at[visit_index];
        if (at[visit_index] > 0 && step % every == 0)
            for (const std::size_t k : rs.time_panels) panels_[k].marks->add(worker, q, v, count);
        if (step != to) return;
        for (const std::size_t k : rs.now_panels) panels_[k].now->add(worker, q, v, count);
        if (tail)
            for (const std::size_t k : rs.time_panels) panels_[k].now->add(worker, q, v, count);
    };
    std::int64_t* nonfinite = b.result.nonfinite_step.data();
    if (rs.stepper) {
        if (!rs.stepper->step_visiting(b.spec.dt, to - from, at, visit, nonfinite, from))
            options_.stop.throw_if_requested(options_.undone);
    } else {
        // a general force law: sim::resume from visit to visit, then the states in place
        std::int64_t done = 0;
        for (std::size_t v = 0; v < at.size(); ++v) {
            if (at[v] > done) {
                sim::RunParams p = rs.run.params;
                p.steps = at[v] - done, p.every = 1, p.first_step = from + done;
                p.stop = options_.stop;
                const sim::RunResult piece = sim::resume(*b.spec.scheme, b.final_state, p);
                options_.stop.throw_if_requested(options_.undone);
                for (std::size_t i = 0; i < piece.nonfinite_step.size(); ++i)
                    if (piece.nonfinite_step[i] >= 0 && nonfinite[i] < 0)
                        nonfinite[i] = p.first_step + piece.nonfinite_step[i];
                done = at[v];
            }
            visit_columns(
                b.final_state, workers_,
                [&](std::size_t worker, std::size_t first, const double* q, const double* vv,
                    std::size_t count) { visit(worker, v, first, q, vv, count); });
        }
    }
    rs.steps = to;
    b.last_step = to;
}

const std::vector<sim::BatchRun>& DensityStream::until(double t) {
    PHASESPACE_CHECK(binned_);
    for (Panel& p : panels_) p.now->clear();
    for (std::size_t j = 0; j < runs_.size(); ++j) {
        const std::int64_t steps = std::clamp<std::int64_t>(std::llround(t / runs_[j].spec.dt), 0,
                                                            run_state_[j].run.params.steps);
        step_to(j, steps);
        runs_[j].cut_time = t;
    }
    return runs_;
}

const std::vector<sim::BatchRun>& DensityStream::to_end() {
    PHASESPACE_CHECK(binned_);
    for (Panel& p : panels_) p.now->clear();
    for (std::size_t j = 0; j < runs_.size(); ++j) {
        step_to(j, run_state_[j].run.params.steps);
        runs_[j].cut_time = -1;
    }
    return runs_;
}

void DensityStream::put_counts(plot::Figure& figure) {
    PHASESPACE_CHECK(binned_);
    for (Panel& p : panels_) {
        plot::Panel& panel = figure.panels.at(p.figure_panel);
        PHASESPACE_CHECK(panel.density.has_value());
        plot::DensityGrid g;
        p.now->grid_into(g);
        if (p.time) {
            p.marks->grid_into(p.scratch);
            g.max_count = 0, g.total = 0;
            for (std::size_t i = 0; i < g.counts.size(); ++i) {
                g.counts[i] += p.scratch.counts[i];
                g.max_count = std::max(g.max_count, g.counts[i]);
                g.total += g.counts[i];
            }
        }
        panel.density->counts = std::move(g);
    }
}

StreamedStill stream_still(const scene::Scene& s, const text::Font& font, float scale,
                           StreamOptions options) {
    StreamedStill out;
    out.stream = std::make_unique<DensityStream>(s, std::move(options));
    out.stream->bin_for(font, scale);
    out.figure = build_scene_figure(s, out.stream->to_end());
    out.stream->put_counts(out.figure.figure);
    return out;
}

SceneFigure streamed_scene_figure(const scene::Scene& s, const text::Font& font, float scale,
                                  StreamOptions options) {
    return std::move(stream_still(s, font, scale, std::move(options)).figure);
}

}  // namespace phasespace::figure

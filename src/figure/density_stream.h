#pragma once
// Density panels without trajectories: a scene whose runs only density panels read is stepped
// in place from frame time to frame time (sim::TileStepper under the linear law, sim::resume
// under a general one), and its panels' states are binned while they are stepped, into one
// histogram per panel and thread. Memory: the runs' ensembles and the panels' counts, never
// springs x samples.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/stop.h"
#include "figure/runs.h"
#include "figure/scene_figure.h"
#include "plot/figure.h"
#include "scene/scene.h"
#include "sim/run.h"
#include "sim/stepper.h"
#include "text/font.h"

namespace phasespace::figure {

/// Whether `scene` streams (scene::streams_density): only density panels read its runs. The
/// figure of a streamed run has the bytes of the recorded run's.
bool density_streams(const scene::Scene& scene);

/// How a DensityStream steps: which springs, and when it stops.
struct StreamOptions {
    /// only springs [first_spring, end_spring) of the scene's ensemble (a shard, as
    /// SimulateOptions takes them: each spring with the values it has in the whole run)
    std::size_t first_spring = 0;
    std::size_t end_spring = static_cast<std::size_t>(-1);
    /// seen between tiles of springs (and within 256 steps under a general force law): until()
    /// and to_end() then throw core::Interrupted "interrupted by SIGINT; `undone`" and the
    /// stream is spent (its states stepped in some tiles and not in others)
    core::StopToken stop;
    std::string undone = "the density panels were not stepped to the end";
};

/// A scene's runs stepped without trajectories, their density panels binned as they go.
class DensityStream {
  public:
    /// The runs of `scene` (scene_runs on scene_ensemble, validated as sim::run validates
    /// them: InvalidInput) at step 0. density_streams(scene) must hold; `scene` must outlive
    /// the stream.
    explicit DensityStream(const scene::Scene& scene, StreamOptions options = {});
    ~DensityStream();
    DensityStream(const DensityStream&) = delete;
    DensityStream& operator=(const DensityStream&) = delete;

    /// The runs as they stand: final_state at step last_step, the initial states in
    /// BatchRun::initial, no trajectory (figure/samples.h reads them as two samples).
    const std::vector<sim::BatchRun>& runs() const { return runs_; }

    /// Bins the density panels as `layout` lays them out at `scale` output px per logical px
    /// (layout_figure of build_scene_figure(scene, runs()), before any step: a density =
    /// "time" panel counts sample 0 here). Once, before until() or to_end().
    void bin_for(const plot::FigureLayout& layout, float scale);
    /// bin_for the layout of the scene's figure of runs() set in `font` (a canvas's).
    void bin_for(const text::Font& font, float scale);

    /// Steps every run to round(t / dt) steps (at most its steps; never back), as
    /// sim::WindowedRecording::until does: an animation frame at time t (cut_time = t). Throws
    /// core::Interrupted as StreamOptions::stop says.
    const std::vector<sim::BatchRun>& until(double t);
    /// Steps every run to its last step: a still (cut_time = -1).
    const std::vector<sim::BatchRun>& to_end();

    /// Sets Density::counts of every density panel of `figure` (build_scene_figure of runs())
    /// to the counts of the states the runs have passed through as the panel asks: their
    /// current states, or with density = "time" every sample up to them.
    void put_counts(plot::Figure& figure);

  private:
    struct Panel;
    struct Run;
    void step_to(std::size_t run, std::int64_t steps);

    const scene::Scene& scene_;
    StreamOptions options_;
    std::size_t workers_ = 1;
    std::shared_ptr<const sim::Ensemble> initial_;
    std::vector<sim::BatchRun> runs_;
    std::vector<Run> run_state_;
    std::vector<Panel> panels_;
    bool binned_ = false;
};

/// A still streamed to its end: the stream (its runs) and the figure of them with the counts.
struct StreamedStill {
    std::unique_ptr<DensityStream> stream;
    SceneFigure figure;
};

/// The still of `scene` (density_streams): its runs streamed to their end and the figure of
/// them with its density panels' counts put in, laid out with `font` at `scale` output px per
/// logical px: the figure build_scene_figure makes of simulate_scene's runs, without their
/// trajectories. The one streamed path of every still (render, golden, session, server).
StreamedStill stream_still(const scene::Scene& scene, const text::Font& font, float scale,
                           StreamOptions options = {});

/// stream_still's figure.
SceneFigure streamed_scene_figure(const scene::Scene& scene, const text::Font& font, float scale,
                                  StreamOptions options = {});

}  // namespace phasespace::figure

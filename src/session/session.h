#pragma once
// The session layer owns `phasespace interactive`: a scene kept alive with its runs and canvas,
// and the text and JSON commands that change, step, show, render and save it. It may use the
// layers below it (core through animation: scene, figure, animation, analysis, render, io);
// only app is above it, and app does the terminal I/O.
//
// An interactive session: one scene, its simulation and one GL canvas kept alive while the
// scene is changed, stepped and looked at (`phasespace interactive`). No terminal I/O here:
// the drivers (app/interactive.cpp) read commands and print replies.

#include <csignal>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/stop.h"
#include "figure/density_stream.h"
#include "figure/render.h"
#include "io/image.h"
#include "render/backend.h"
#include "scene/scene.h"
#include "sim/run.h"

namespace phasespace::session {

struct SessionOptions {
    /// Where the preview PNG is kept up to date; empty = no preview.
    std::filesystem::path preview = "output/preview.png";
    /// "KEY=VALUE" overrides applied to the scene file first, as `render --set` does.
    std::vector<std::string> overrides;
    render::Backend backend = render::Backend::auto_;
    figure::RenderOverrides render;  ///< --font and --shader-dir
    /// `animate`: a progress line on stderr.
    bool progress = false;
    /// `animate`: asks to stop after the frame in progress.
    core::StopToken stop;
};

/// One run (a scheme at a time step) at the session's clock, as `show` reports it. The values
/// are the first spring's (the first initial state at the first m, k, c).
struct RunStatus {
    std::string scheme;  ///< registry name
    double dt = 0;       ///< time step [s]
    std::int64_t step = 0;
    double t = 0;         ///< step * dt [s]
    double q = 0, v = 0;  ///< state [m], [m/s]
    double energy = 0;    ///< m v^2/2 + k q^2/2 [J]
    double energy0 = 0;   ///< the same at t = 0 [J]
    double drift = 0;     ///< energy / energy0 - 1 (energy - energy0 when energy0 = 0)
    double det = 0;       ///< det M: phase-area factor per step
    double spectral_radius = 0;
    std::string verdict;  ///< "spirals out", "spirals in", "closed" or "grows linearly"
    std::size_t springs = 0;
    std::size_t diverged = 0;  ///< springs that left the finite numbers
};

/// The scene file plus the session's changes. The clock is the scene's run length: its
/// sim.duration when it has one (then `set sim.dt` keeps the simulated time), else its
/// sim.steps (then `set sim.dt` keeps the step count), exactly as `--set sim.dt=...` on the
/// file would. The figure shows every run from t = 0 up to the clock.
///
/// Every change is validated before it is applied; a change that fails throws InvalidInput
/// (the message names the command) and leaves the session as it was. Changes re-render the
/// preview (when options.preview is set), written atomically.
class Session {
  public:
    /// Opens `scene_text` (named `source` in messages), applies options.overrides, creates the
    /// GL canvas and writes the first preview. Throws InvalidInput (a bad scene or override) or
    /// Error (GL set-up, an unwritable preview).
    Session(std::string scene_text, std::filesystem::path source, SessionOptions options = {});

    /// `set KEY VALUE`: VALUE is TOML text (a bare word is a string), validated as in a scene
    /// file; `command` names the change in messages ("set sim.dt -1").
    void set(std::string_view key, std::string_view value, std::string_view command = {});
    /// `scheme NAMES`: sim.schemes = NAMES (comma-separated names, "lecture" or "all").
    void set_schemes(std::string_view names, std::string_view command = {});
    /// `step N`: every run advances n >= 0 steps. With sim.duration and several sim.dt values
    /// a step is not one time span: throws InvalidInput (use run()).
    void step(std::int64_t n, std::string_view command = {});
    /// `run T`: every run advances `seconds` >= 0 of simulated time (round(T / dt) steps when
    /// the clock counts steps, which needs a single sim.dt).
    void run(double seconds, std::string_view command = {});
    /// `reset`: back to t = 0 (the initial states), keeping every setting.
    void reset();

    /// `render [PATH]`: writes the current figure as a PNG to `path` (empty: the scene's
    /// output name in output/, as `phasespace render` does) and returns where it went.
    std::filesystem::path render(const std::filesystem::path& path = {});
    /// `animate PATH`: the runs from t = 0 to the clock as frames, a GIF, MP4 or WebM (by the
    /// extension, as `phasespace animate -o PATH`). Returns the number of frames.
    std::int64_t animate(const std::filesystem::path& path);
    /// `save PATH`: the current scene (clock included) as a scene file that renders the same
    /// figure, written atomically.
    void save(const std::filesystem::path& path) const;

    /// `show`: every run (sim.schemes x sim.dt, in that order) at the clock.
    std::vector<RunStatus> status();

    /// The current scene: the file, the changes and the clock.
    const scene::Scene& scene() const { return current_; }
    /// The current figure (rendered when something changed since the last call).
    const io::Image& image();
    /// Where the preview goes (empty: none).
    const std::filesystem::path& preview_path() const { return options_.preview; }
    /// The scene keys that `set` knows for the current scene ("figure.width", "panel[0].kind",
    /// ...), for completion.
    std::vector<std::string> keys() const;

  private:
    struct Clock {
        bool in_time = true;     ///< true: sim.duration; false: sim.steps
        double t = 0;            ///< [s]
        std::int64_t steps = 0;  ///< steps mode
    };
    static Clock clock_of(const scene::Scene& base);
    /// `base` with its run length set by `clock`, validated as a scene file would be.
    static scene::Scene with_clock(const scene::Scene& base, const Clock& clock,
                                   std::string_view command);
    /// Makes (base, clock) current and refreshes the preview.
    void commit(scene::Scene base, Clock clock, std::string_view command);
    void refresh_preview();
    const std::vector<sim::BatchRun>& runs();

    std::string text_;
    std::filesystem::path source_;
    SessionOptions options_;
    std::vector<std::string> overrides_;  ///< options.overrides, then every `set` that took
    scene::Scene base_;                   ///< the file with overrides_ applied
    Clock clock_;
    scene::Scene current_;  ///< base_ at clock_
    figure::SceneRenderer renderer_;
    /// of current_ when runs_valid_; else their buffers wait to be reused by the next runs
    std::vector<sim::BatchRun> runs_;
    /// of current_ when runs_valid_ and its runs stream (figure::density_streams): its runs
    /// and figure (with the counts) instead of runs_
    std::optional<figure::StreamedStill> still_;
    bool runs_valid_ = false;
    std::optional<io::Image> image_;  ///< of current_, when rendered
};

/// Keeps freed memory in the process instead of returning it to the kernel: a session renders
/// same-size buffers (the image, the PNG) after every command, and the page faults of fresh
/// 4 MB buffers were about half of the preview latency on the project's machines. Process-wide
/// (glibc mallopt); `phasespace interactive` and its benchmark call it once.
void keep_freed_memory();

}  // namespace phasespace::session

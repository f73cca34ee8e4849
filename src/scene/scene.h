#pragma once
// The scene layer owns the scene file: its data model (this header), the parser split by table
// (parse_*.cpp over the located-error Reader of reader.h), --set overrides, the checks that
// refuse what sim would reject before anything runs (validate.cpp), the cost model of a request
// checked against its budgets (cost.h), and writing a scene back
// (write.cpp). It may use core, sim (scheme names, run parameters, ensembles) and toml; it
// knows nothing of figures, rendering or the command line.
//
// A scene: everything one figure needs, read from a TOML file (see assets/docs/scene-format.md)
// and validated, so that nothing downstream has to check it again.

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sim/ensemble.h"
#include "sim/initial_conditions.h"
#include "sim/run.h"

namespace phasespace::scene {

/// [model]: the springs' parameters; each key is a value, a list or a range in the file.
struct Model {
    std::vector<double> m{1};    ///< masses [kg]
    std::vector<double> k{100};  ///< stiffnesses [N/m]
    std::vector<double> c{0};    ///< damping coefficients [N s/m]
    /// the force law: "linear", a preset (sim/force.h) or an expression of t, q, v, m, k, c
    /// and the params
    std::string force = "linear";
    /// named parameters of the force law (preset parameters, expression names, and the drive's
    /// F0 and Omega), each a value, a list or a range, in file order
    std::vector<std::pair<std::string, std::vector<double>>> params;
    bool drive = false;  ///< [model] drive = { F0, Omega } adds F0 cos(Omega t) to a preset

    bool operator==(const Model&) const = default;
    /// The force law (parsed again; the scene's parse validated it).
    sim::ForcePtr force_law() const;
    /// The values of a force parameter: the file's, else the law's default.
    std::vector<double> param_values(const sim::ForceParam& p) const;
    /// Springs per initial state: |m| |k| |c| and the product of the parameters' counts.
    double combinations() const;
};

enum class InitialKind { single, ring, disk, grid, line, random };

/// [initial]: the initial states.
struct Initial {
    InitialKind kind = InitialKind::single;
    double q0 = 1, v0 = 0;  ///< single: the state; ring, disk: the centre [m], [m/s]
    std::size_t n = 1;      ///< ring, disk, line, random: number of states
    double radius = 0.2;    ///< ring, disk: radius along q [m]
    /// ring, disk: radius along v [m/s]; a file without it gets radius * sqrt(k/m) of the
    /// first spring, so that the ring is round in a phase portrait with equal aspect
    double radius_v = 2;
    std::size_t nq = 10, nv = 10;          ///< grid: points along q and v
    std::array<double, 2> q_range{-1, 1};  ///< grid, random [m]
    std::array<double, 2> v_range{-1, 1};  ///< grid, random [m/s]
    std::array<double, 2> from{0, 0};      ///< line: first state (q, v)
    std::array<double, 2> to{1, 0};        ///< line: last state (q, v)
    std::uint64_t seed = 1;                ///< random

    bool operator==(const Initial&) const = default;
};

/// The registry names of the lecture's five schemes (sim::lecture_schemes()), the default.
std::vector<std::string> lecture_scheme_names();

/// The default of sim.output_budget: 16 GiB.
inline constexpr std::size_t kDefaultOutputBudget = std::size_t{16} << 30;

/// [sim]: what is run.
struct Simulation {
    std::vector<std::string> schemes = lecture_scheme_names();  ///< registry names
    std::vector<double> dt{0.01};    ///< time steps [s]; runs are schemes x dt
    std::int64_t steps = 1000;       ///< steps per run (when duration is not set)
    std::optional<double> duration;  ///< simulated time [s]: steps = round(duration / dt)
    std::int64_t every = 1;          ///< record every n-th step (and the last)
    int threads = 0;                 ///< 0 = all cores
    std::size_t memory_budget = sim::kDefaultMemoryBudget;  ///< bytes (scene/cost.h)
    double work_budget = sim::kMaxSpringSteps;              ///< spring-steps (scene/cost.h)
    std::size_t output_budget = kDefaultOutputBudget;       ///< bytes written (scene/cost.h)
    double newton_tolerance = 1e-12;  ///< implicit schemes under a general force (sim/run.h)
    int newton_iterations = 50;       ///< Newton iterations per step at most

    bool operator==(const Simulation&) const = default;
};

/// stability: |R(z)| <= 1 regions in the complex plane (schemes with a stability function);
/// spectral_radius, period_error: the undamped step against omega dt; eigenvalues: the step
/// matrix's eigenvalues in the complex plane as omega dt sweeps a range.
enum class PanelKind {
    phase,
    energy,
    position,
    stability,
    convergence,
    spectral_radius,
    period_error,
    eigenvalues
};

/// What a panel repeats over when the figure is a grid of small multiples.
enum class Repeat { none, scheme, dt, scheme_dt };

enum class Overlay {
    exact,             ///< the exact orbit / curve, dashed
    modified_ellipse,  ///< symplectic Euler's conserved tilted ellipse
    start_end,         ///< markers at the first and last state
    arrows,            ///< direction arrows along the orbit
    flow_field,        ///< the exact flow field as light arrows
    area,              ///< the phase-area polygon of a ring/disk ensemble, with its area
    divergence,        ///< "diverged at t = ..." where a run leaves the finite numbers
    energy_sketch,     ///< the axes q = 0, v = 0 annotated; inward/outward = losing/gaining energy
    // the phase portrait of the force law (analysis/phase_portrait.h), phase panels only
    equilibria,    ///< rest points, one marker shape and legend entry per class
    nullclines,    ///< q' = 0 (v = 0) and v' = 0 (f = 0), at t = 0
    streamlines,   ///< evenly spaced streamlines of the field at t = 0
    levels,        ///< energy level sets (a force of q alone)
    separatrices,  ///< the energy level through each saddle (a force of q alone)
    reference,     ///< RK4 refined until halving Delta t changes nothing visible
    poincare,      ///< the state once per drive period, as dots (a driven force)
    final_states,  ///< phase panels: a dot at every spring's last state (dephasing)
};

/// How a panel draws a run's samples: joined by lines, as markers (iterates), or both.
/// density (phase panels): every spring's current state binned per pixel, colour-mapped.
enum class Draw { automatic, lines, markers, both, density };

/// The samples per period below which `draw = "auto"` draws markers: fewer, and the straight
/// segments between iterates visibly leave the orbit they lie on.
inline constexpr double kMarkersBelowSamplesPerPeriod = 16;

/// What a phase panel's automatic window fits.
enum class Window {
    exact,   ///< the exact orbits (x 1.45); a run that leaves it is clipped and noted
    orbits,  ///< the drawn orbits, whole, with a margin
};

/// The spring parameter a phase panel maps to colour (with a colour bar).
enum class ColorBy { none, m, k, c };

/// Whether a vector figure draws a panel's curves and fills as an embedded image.
enum class Raster { automatic, always, never };

/// What `render` writes: a PNG, or a vector figure (PDF, SVG).
enum class Format { png, pdf, svg };

/// [[panel]]: one panel, or a family of them (see `repeat`).
struct Panel {
    PanelKind kind = PanelKind::phase;
    Repeat repeat = Repeat::none;
    std::string title;                 ///< markup; "{scheme}" and "{dt}" expand per repeated panel
    std::vector<std::string> schemes;  ///< subset of sim.schemes; empty = all
    std::vector<double> dt;            ///< subset of sim.dt; empty = all
    std::vector<Overlay> overlays;
    std::optional<std::array<double, 2>> x_limits, y_limits;  ///< fixed limits; none = auto
    /// one unit of q as long as omega units of v; a file without it gets true for phase
    /// panels and false for the others
    bool equal_aspect = true;
    bool log_y = false;            ///< energy and convergence panels (parsed: true for convergence)
    std::string x_label, y_label;  ///< markup; empty = the kind's default
    bool legend = true;
    Draw draw = Draw::automatic;       ///< phase, energy and position panels
    Window window = Window::exact;     ///< phase panels
    ColorBy color_by = ColorBy::none;  ///< phase panels
    bool density_log = true;           ///< draw = "density": log (true) or linear colour scale
    /// draw = "density": every sample up to the frame binned (time-integrated), or only the
    /// current states
    bool density_time = false;
    bool wrap_angle = false;  ///< phase panels: q drawn wrapped into (-pi, pi] (an angle)
    // convergence panels
    double convergence_duration = 1.0;                ///< T of the global error [s]
    std::array<double, 2> convergence_dt{1e-3, 0.1};  ///< dt range [s]
    int convergence_points = 8;                       ///< dt values, log-spaced
    // spectral-radius, period-error and eigenvalues panels: the omega dt range swept
    std::array<double, 2> omega_dt{0, 3};
    /// vector output: the curves and fills as an image (automatic: above a segment count)
    Raster raster = Raster::automatic;

    bool operator==(const Panel&) const = default;
};

/// plot::make_theme's names; "transparent" (the old name) reads as transparent_light.
enum class Theme { light, dark, transparent_light, transparent_dark };

/// [figure]: the image.
struct Figure {
    std::string title, subtitle;      ///< markup
    int width = 1920, height = 1080;  ///< logical px
    float scale = 1;                  ///< output px per logical px
    Theme theme = Theme::light;
    int samples = 1;                        ///< 1 or 4 (MSAA)
    int rows = 0, columns = 0;              ///< panel grid; 0 = chosen from the panel count
    bool share_x = false, share_y = false;  ///< shared axis limits across panels
    std::string output;  ///< file name in the output folder; empty = scene file stem + ".png"
    /// The physical size in points (1/72 in) when figure.size gives one: width and height are
    /// then size x 96 / 72 logical px (1 px = 0.75 pt, as in CSS).
    std::optional<std::array<double, 2>> size_pt;
    /// Output px per inch of a PNG when figure.dpi gives it (scale is then dpi / 96); a vector
    /// page is width x 0.75 pt wide (size_pt when given), whatever the dpi.
    std::optional<double> dpi;
    std::optional<Format> format;  ///< none: from the output's extension, else PNG

    bool operator==(const Figure&) const = default;
};

/// [animation]: how `phasespace animate` turns the run into frames. Frame k shows the run up to
/// t_k = k / fps * time_scale (clamped to the run's end).
struct Animation {
    double fps = 30;                     ///< frames per second of video, 1 ... 240
    std::optional<double> duration;      ///< seconds of video; none = from frames or the run
    std::optional<std::int64_t> frames;  ///< frame count; none = from duration or the run
    double time_scale = 1;               ///< simulated seconds per second of video
    std::optional<double> trail;         ///< seconds of history shown, fading; none = all
    bool markers = true;                 ///< a marker at each orbit's current state
    bool label = true;                   ///< the running label "t = 1.25 s"

    bool operator==(const Animation&) const = default;
};

struct Scene {
    std::filesystem::path source;  ///< the file it was read from ("<string>" otherwise)
    Figure figure;
    Model model;
    Initial initial;
    Simulation sim;
    std::vector<Panel> panels;  ///< empty = one phase panel repeated per scheme
    /// set when the file has an [animation] table; a still render then draws the frame at the
    /// run's end (current-state markers, label, trail)
    std::optional<Animation> animation;

    bool operator==(const Scene&) const = default;
};

/// Reads and validates a scene file, applying `overrides` ("key.path=value", as in
/// `--set sim.dt=0.05`) before validation. Throws InvalidInput "file:line:column: key: what
/// was expected" (or "--set ...: ..." for an override); a file with no keys (empty, blank or
/// comments only) is an error too; ReadError when the file cannot be read.
Scene load_scene(const std::filesystem::path& path, const std::vector<std::string>& overrides = {});

/// The same from text; `source` names it in messages.
Scene parse_scene(std::string_view toml_text, const std::filesystem::path& source,
                  const std::vector<std::string>& overrides = {});

/// The initial states the scene describes.
std::vector<sim::PhasePoint> initial_states(const Scene& scene);

/// How many states initial_states returns, counted, not built.
std::size_t state_count(const Scene& scene);

/// The scene's ensemble (initial states x m x k x c).
sim::Ensemble make_ensemble(const Scene& scene);

/// The run parameters of the scene at time step `dt` (steps from duration when it is set).
sim::RunParams run_params(const Scene& scene, double dt);

/// Whether the scene's runs stream (figure/density_stream.h): it has a phase panel with draw =
/// "density", every panel that reads the runs (phase, energy, position) is one, and none takes
/// its window from the samples (window = "orbits" in a still, unless x_limits and y_limits are
/// both given). Such a scene records no trajectory: no trajectory budget applies to it.
bool streams_density(const Scene& scene);

/// Writes the scene back as TOML that parses to the same Scene.
std::string to_toml(const Scene& scene);

}  // namespace phasespace::scene

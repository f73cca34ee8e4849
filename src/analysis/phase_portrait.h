#pragma once
// The phase portrait of one spring's force law m q'' = f(t, q, v) over a window of the (q, v)
// plane: the vector field, nullclines, evenly spaced streamlines, energy level sets and
// separatrices, a reference solution where no exact one exists, and the stroboscopic
// (Poincare) section of a driven law. Curves are point lists broken by NaN points, so that a
// list draws as one broken polyline (as stability_boundary's).

#include <cstddef>
#include <functional>
#include <glm/vec2.hpp>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "analysis/force_analysis.h"
#include "sim/ensemble.h"
#include "sim/scheme.h"

namespace phasespace::analysis {

/// A rectangle of the phase plane: q in [q0, q1] [m], v in [v0, v1] [m/s].
struct PhaseWindow {
    double q0 = -1, q1 = 1, v0 = -1, v1 = 1;
};

/// Spring i's law as a function of (t, q, v): f [N] and the state's rate (q', v') = (v, f / m).
class SpringLaw {
  public:
    SpringLaw(const sim::Ensemble& e, std::size_t i);
    /// f(t, q, v) [N].
    double force(double t, double q, double v) const;
    /// (q', v') at (t, q, v).
    glm::dvec2 rate(double t, double q, double v) const;
    /// V(q) = -integral_0^q f(0, s, 0) ds (sim::ForceLaw::potential); nullopt when f depends
    /// on v or t.
    std::optional<double> potential(double q) const;
    /// m v^2 / 2 + V(q); nullopt as potential().
    std::optional<double> energy(double q, double v) const;
    double mass() const { return m_; }

  private:
    sim::ForcePtr law_;
    mutable std::vector<double> x_;
    mutable std::unordered_map<double, std::optional<double>> potential_cache_;
    double m_ = 1;
};

/// The level set g(q, v) = level over the window, by marching squares on an nx x ny grid
/// (nx, ny >= 2); each crossing of a cell edge refined by bisection on g along that edge, so
/// every point lies on the level set to the bisection's precision. Segments, two points and a
/// NaN point each; a saddle cell (all four edges crossed) is split by the cell centre's value.
std::vector<glm::dvec2> level_set(const std::function<double(double, double)>& g,
                                  const PhaseWindow& w, int nx, int ny, double level);

/// The nullclines at time t: q' = 0 (the line v = 0 across the window) and v' = 0 (f(t, q, v)
/// = 0, by level_set on an nx x ny grid).
struct Nullclines {
    std::vector<glm::dvec2> v_zero;  ///< q' = 0
    std::vector<glm::dvec2> f_zero;  ///< v' = 0
};
Nullclines nullclines(const SpringLaw& law, double t, const PhaseWindow& w, int nx = 161,
                      int ny = 121);

/// Streamlines of the field at time t, evenly spaced (Jobard and Lefer 1997): in window
/// fractions (the window mapped to the unit square, so that q and v weigh alike), each line is
/// traced both ways from its seed by RK2 on the unit direction field with step `step`, and
/// stops where it comes closer than `separation * stop_ratio` to another line (or to an older
/// part of itself: a closed orbit), leaves the window, reaches a rest point (|rate| ~ 0) or
/// `max_points`. Seeds are tried in a fixed order: the window's centre, then points
/// `separation` to either side of every accepted line's points, then a regular grid; a seed
/// closer than `separation` to a line is skipped. Deterministic.
struct StreamlineParams {
    double separation = 0.06;       ///< between neighbouring lines, in window fractions
    double stop_ratio = 0.5;        ///< a line stops at separation * stop_ratio from the others
    double step = 0.004;            ///< tracing step, in window fractions
    std::size_t max_points = 4000;  ///< per direction of one line
    std::size_t max_lines = 400;
};
/// Each line a point list in data coordinates, tracing forward in time from its first point.
std::vector<std::vector<glm::dvec2>> streamlines(const SpringLaw& law, double t,
                                                 const PhaseWindow& w,
                                                 const StreamlineParams& params = {});

/// `count` energy levels over the window for level sets: E_min + (E_max - E_min) s^2 for s =
/// j / (count + 1), j = 1 ... count, with E_min, E_max the energy's extremes on a 64 x 64 grid
/// (equal steps in s space near-harmonic minima evenly). Empty when the law has no energy.
std::vector<double> energy_levels(const SpringLaw& law, const PhaseWindow& w, int count = 8);

/// The level sets of the energy at `level` (level_set of SpringLaw::energy); empty without an
/// energy.
std::vector<glm::dvec2> energy_level_set(const SpringLaw& law, const PhaseWindow& w, double level,
                                         int nx = 161, int ny = 121);

/// The separatrices in the window: the energy level through each saddle (one per distinct
/// energy), with the saddles it passes through. Empty without an energy or a saddle.
struct Separatrix {
    double energy = 0;
    std::vector<double> saddles;  ///< q of the saddles at that energy
    std::vector<glm::dvec2> points;
};
std::vector<Separatrix> separatrices(const sim::Ensemble& e, std::size_t i, const PhaseWindow& w,
                                     int nx = 161, int ny = 121);

/// q wrapped into (-pi, pi] (an angle).
double wrap_angle(double q);

/// An orbit with q wrapped into (-pi, pi]; a NaN point between samples where the wrap jumps
/// (|q| moves by more than pi), so that no line crosses the window.
std::vector<glm::dvec2> wrap_orbit(const std::vector<glm::dvec2>& orbit);

/// A reference solution for spring i from (q0, v0) over [0, duration]: RK4 at dt, halved until
/// halving changes the orbit by at most `tolerance` (in window fractions, at every common
/// sample), from dt_start down to at most `max_halvings` halvings and `max_steps` steps a pass
/// (converged = false when it stops there).
struct ReferenceParams {
    double dt_start = 0.01;
    double tolerance = 1e-3;  ///< of the window's width and height
    int max_halvings = 12;
    double max_steps = 2e7;      ///< RK4 steps one pass may take; no halving beyond
    std::size_t samples = 2000;  ///< points of the returned orbit (about)
};
struct Reference {
    std::vector<glm::dvec2> orbit;  ///< (q, v) at `samples` evenly spaced times
    double dt = 0;                  ///< the Delta t used
    double deviation = 0;           ///< the last halving's change, in window fractions
    bool converged = false;
};
Reference reference_solution(const sim::Ensemble& e, std::size_t i, double q0, double v0,
                             double duration, const PhaseWindow& w,
                             const ReferenceParams& params = {});

/// The stroboscopic section of spring i driven at Omega: the state at t = n 2 pi / Omega for
/// n = skip ... skip + count - 1, by RK4 at `steps_per_period` steps per drive period.
std::vector<glm::dvec2> poincare_section(const sim::Ensemble& e, std::size_t i, double q0,
                                         double v0, double omega, std::size_t skip,
                                         std::size_t count, int steps_per_period = 400);

}  // namespace phasespace::analysis

#pragma once
// Initial-condition generators for ensembles, and parameter variation across them.

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "sim/ensemble.h"

namespace phasespace::sim {

/// A point (q, v) of phase space.
struct PhasePoint {
    double q = 0;  ///< [m]
    double v = 0;  ///< [m/s]
};

/// A (q, v) box.
struct PhaseBox {
    double q_min = -1, q_max = 1, v_min = -1, v_max = 1;
};

/// nq x nv points on a regular grid spanning the box (corners included; one point per axis
/// sits at the box's centre), q fastest.
std::vector<PhasePoint> grid_points(std::size_t nq, std::size_t nv, const PhaseBox& box);

/// n points evenly spaced on the ellipse of radii (rq, rv) around `centre`, starting at
/// angle 0 (centre + (rq, 0)) and going counter-clockwise in the (q, v) plane.
std::vector<PhasePoint> ring_points(std::size_t n, PhasePoint centre, double rq, double rv);

/// n points filling the ellipse of radii (rq, rv) around `centre` evenly: a Vogel (sunflower)
/// spiral, point i at radius sqrt((i + 1/2) / n) and angle i times the golden angle.
std::vector<PhasePoint> disk_points(std::size_t n, PhasePoint centre, double rq, double rv);

/// n points evenly spaced on the segment from a to b (both ends included; n = 1 gives a).
std::vector<PhasePoint> segment_points(std::size_t n, PhasePoint a, PhasePoint b);

/// n points uniform in the box from a seeded 64-bit Mersenne twister (the same points for
/// the same seed on every platform).
std::vector<PhasePoint> random_points(std::size_t n, std::uint64_t seed, const PhaseBox& box);

/// The velocity radius of a ring or disk of position radius `radius` when none is given, the one
/// rule for `simulate --ensemble ring:N:R` and a scene's [initial] ring: radius * sqrt(k / m),
/// with m and k the first spring's, so that the exact flow (which turns (q, v / omega) on
/// circles) keeps the ring an ellipse of the same shape. Not finite when k / m overflows.
double default_radius_v(double radius, double m, double k);

/// Parses an --ensemble spec, with `centre` = (q0, v0) for ring and disk:
///   single | ring:N:R[:RV] | disk:N:R[:RV] | grid:NQ:NV:QMIN:QMAX:VMIN:VMAX |
///   line:N:QA:VA:QB:VB | random:N:SEED:QMIN:QMAX:VMIN:VMAX
/// RV defaults to default_radius_v(R, m, k), m and k the first spring's mass and stiffness.
/// Throws InvalidInput naming the bad field, and (before allocating) when the spec asks for
/// more than `max_points` points.
std::vector<PhasePoint> parse_initial_conditions(std::string_view spec, PhasePoint centre,
                                                 double m = 1, double k = 1,
                                                 std::size_t max_points = SIZE_MAX);

/// Parses a parameter's values: "100", a list "50,100,200", or "lin:A:B:N" / "log:A:B:N" for
/// N values from A to B evenly or geometrically spaced. `what` names the option in errors; more
/// than `max_values` values are refused before allocating.
std::vector<double> parse_parameter_values(std::string_view spec, std::string_view what,
                                           std::size_t max_values = SIZE_MAX);

/// The ensemble of every combination of initial state x m x k x c, in that nesting order
/// (spring index = ((state * |m| + im) * |k| + ik) * |c| + ic). Throws InvalidInput when
/// a list is empty or the ensemble would exceed `memory_budget` bytes, before allocating.
Ensemble make_ensemble(const std::vector<PhasePoint>& states, const std::vector<double>& m,
                       const std::vector<double>& k, const std::vector<double>& c,
                       std::size_t memory_budget = kDefaultMemoryBudget);

/// make_ensemble() under a force law: every combination of state x m x k x c x the law's
/// parameters (params[j] the values of force->params()[j]; the last varies fastest).
Ensemble make_ensemble(const std::vector<PhasePoint>& states, const std::vector<double>& m,
                       const std::vector<double>& k, const std::vector<double>& c,
                       const ForcePtr& force, const std::vector<std::vector<double>>& params,
                       std::size_t memory_budget = kDefaultMemoryBudget);

}  // namespace phasespace::sim

#pragma once
// A scheme's region of absolute stability in the complex plane of z = lambda dt, and its
// boundary |R(z)| = 1 as a contour.

#include <array>
#include <complex>
#include <glm/vec2.hpp>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "sim/scheme.h"

namespace phasespace::analysis {

/// |R(z)| of `scheme` at z = x + i y = lambda dt: the spectral radius of its step matrix on the
/// spring whose eigenvalues are lambda and its conjugate (k/m = |lambda|^2, c/m = -2 Re lambda).
double amplification(const sim::Scheme& scheme, double x, double y);

/// The boundary |R(z)| = 1 over the window x in [x.first, x.second], y in [y.first, y.second],
/// by marching squares on |R| - 1 sampled at nx x ny grid points (nx, ny >= 2): segments, each
/// two points followed by a NaN point, so that the list draws as one broken polyline.
std::vector<glm::dvec2> stability_boundary(const sim::Scheme& scheme, std::pair<double, double> x,
                                           std::pair<double, double> y, int nx, int ny);

/// Whether the scheme has a stability function R(z): its step matrix on the linear model is a
/// function of the system matrix A (so it commutes with A), as for every Runge-Kutta method
/// (explicit or implicit). Partitioned methods (symplectic Euler, Verlet, Yoshida) treat q and
/// v differently: their M does not commute with A and |R(z)| <= 1 is not defined for them.
/// Decided numerically at a few sample springs, never by name.
bool has_stability_function(const sim::Scheme& scheme);

/// Whether two schemes take the same step on the linear model (so have the same R(z) and
/// draw the same curves): their step matrices agree to 1e-12 relative at sample springs
/// (damped and undamped, omega dt from 0.3 to 2.5). Explicit midpoint, Ralston and Heun agree
/// (every 2-stage order-2 explicit RK has R(z) = 1 + z + z^2/2), and so do RK4 and RK4 3/8.
bool same_linear_step(const sim::Scheme& a, const sim::Scheme& b);

/// Groups of indices into `schemes` that take the same linear step (same_linear_step), in the
/// order of their first member.
std::vector<std::vector<std::size_t>> coincident_groups(
    std::span<const sim::Scheme* const> schemes);

/// The stable region |R(z)| <= 1 inside the window, for shading: polygons that tile it. Each
/// of `rows` rows (at its centre y) is split into stable runs (sampled at `columns` points,
/// ends refined by bisection on |R| - 1); runs that overlap one-to-one from row to row form one
/// polygon (left ends up, right ends down), so a disc is one polygon and backward Euler's
/// outside-the-circle region four.
std::vector<std::vector<glm::dvec2>> stable_polygons(const sim::Scheme& scheme,
                                                     std::pair<double, double> x,
                                                     std::pair<double, double> y, int columns,
                                                     int rows);

/// A point well inside the stable cells for a "stable" label: the cell centre farthest (in
/// cells, city-block) from any unstable cell or the window edge; nullopt when none is stable.
std::optional<glm::dvec2> stable_label_point(const sim::Scheme& scheme, std::pair<double, double> x,
                                             std::pair<double, double> y, int nx, int ny);

/// The undamped spring's stability limit: the largest omega dt = x such that every omega dt in
/// (0, x) gives "closed" or "spirals in" (analyse_step), found by a scan of (0, search_to] and
/// bisection to 1e-13 relative. 0 when unstable from the start (forward Euler, Heun); nullopt when
/// stable over the whole scan (backward Euler, implicit midpoint). 2 for symplectic Euler and
/// Verlet (at 2 itself the orbit grows linearly), 1.5734 for Yoshida 4, 2 sqrt 2 for RK4.
std::optional<double> stability_limit(const sim::Scheme& scheme, double search_to = 4);

/// The two eigenvalues of the undamped step at omega dt = x (k/m = 1, dt = x), from M.
std::array<std::complex<double>, 2> eigenvalues(const sim::Scheme& scheme, double omega_dt);

}  // namespace phasespace::analysis

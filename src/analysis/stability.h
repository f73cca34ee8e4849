#pragma once
// A scheme's region of absolute stability in the complex plane of z = lambda dt, and its
// boundary |R(z)| = 1 as a contour.

#include <glm/vec2.hpp>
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

}  // namespace phasespace::analysis

#pragma once
// Plane geometry of phase-space point sets: the convex hull of an ensemble's states and the
// area it encloses (Liouville: a symplectic step keeps it, det M^n scales it).

#include <glm/vec2.hpp>
#include <span>
#include <vector>

namespace phasespace::analysis {

/// The convex hull of `points`, counter-clockwise from the lowest (x, y), without collinear
/// points (Andrew's monotone chain); fewer than three distinct points come back sorted and
/// without duplicates. Of many points only those outside the polygon of their extreme points
/// are sorted (Akl-Toussaint): of a disk of 10^6 states about 3 %.
std::vector<glm::dvec2> convex_hull(std::vector<glm::dvec2> points);

/// The same hull of the points (x[i], y[i]), read from the columns without a copy of them all.
std::vector<glm::dvec2> convex_hull(std::span<const double> x, std::span<const double> y);

/// The area enclosed by `polygon` (shoelace formula), whichever its orientation.
double polygon_area(const std::vector<glm::dvec2>& polygon);

}  // namespace phasespace::analysis

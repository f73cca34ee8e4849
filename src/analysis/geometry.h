#pragma once
// Plane geometry of phase-space point sets: the convex hull of an ensemble's states and the
// area it encloses (Liouville: a symplectic step keeps it, det M^n scales it).

#include <glm/vec2.hpp>
#include <vector>

namespace phasespace::analysis {

/// The convex hull of `points`, counter-clockwise from the lowest (x, y), without collinear
/// points (Andrew's monotone chain); fewer than three distinct points come back sorted and
/// without duplicates.
std::vector<glm::dvec2> convex_hull(std::vector<glm::dvec2> points);

/// The area enclosed by `polygon` (shoelace formula), whichever its orientation.
double polygon_area(const std::vector<glm::dvec2>& polygon);

}  // namespace phasespace::analysis

#pragma once
// The sim layer owns the physics of the mass-spring ensemble: the schemes (one file each under
// schemes/, one step signature), this registry with the facts their users need, ensembles as
// structure-of-arrays columns, runs over the thread pool, trajectories and the windowed
// recording animations use. It may use only core (and Eigen); nothing here knows of files, GL
// or plots.
//
// The scheme registry: every built-in scheme by name, plus explicit Runge-Kutta schemes of any
// Butcher tableau named "tableau:A-rows:b". A scheme's facts (sim::SchemeInfo: name, title,
// colour slot, order, kind, symplectic, modified energy) are set in its own file; adding a
// scheme is that file and one line in the registry's list.

#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "sim/scheme.h"

namespace phasespace::sim {

using SchemePtr = std::shared_ptr<const Scheme>;

/// The built-in schemes: the lecture's five first (forward Euler, Heun, RK4, backward Euler,
/// symplectic Euler), then the others.
std::span<const SchemePtr> builtin_schemes();

/// The five schemes of the lecture notes, in the notes' order.
std::span<const SchemePtr> lecture_schemes();

/// The scheme called `name`, or an explicit RK for "tableau:A-rows:b" (see butcher.h).
/// Throws InvalidInput naming the known schemes.
SchemePtr find_scheme(std::string_view name);

/// "all", "lecture", or comma-separated names; duplicates are an error.
std::vector<SchemePtr> parse_scheme_list(std::string_view list);

}  // namespace phasespace::sim

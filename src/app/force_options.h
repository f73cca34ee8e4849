#pragma once
// --force LAW and --param NAME=VALUES of `simulate` and `schemes`: a force law and its
// parameter columns, as a scene's [model] force / params / drive give them.

#include <string>
#include <vector>

#include "sim/force.h"

namespace phasespace::app {

/// A force law from the command line, with the values of each of its parameters.
struct ForceChoice {
    sim::ForcePtr law;                         ///< null: the linear model
    std::vector<std::vector<double>> columns;  ///< per law->params(): the values given or default
};

/// Parses --force (a preset or an expression) and --param NAME=VALUES (repeatable; VALUES as
/// --k: a value, a list a,b,c, lin:A:B:N or log:A:B:N). F0 and Omega on a preset switch its
/// drive F0 cos(Omega t) on. Throws InvalidInput naming the flag (and the column inside an
/// expression).
ForceChoice parse_force_options(const std::string& force, const std::vector<std::string>& params);

}  // namespace phasespace::app

#pragma once
// Helpers shared by the simulation tests.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "sim/run.h"

namespace phasespace::test {

/// Steps one spring `steps` steps of `scheme` (1 thread) and returns its final (q, v).
inline std::pair<double, double> step_single(const sim::Scheme& scheme, double m, double k,
                                             double c, double q, double v, double dt, long steps) {
    sim::Ensemble e;
    e.add(q, v, m, k, c);
    sim::RunParams p;
    p.dt = dt;
    p.steps = steps;
    p.threads = 1;
    sim::run(scheme, e, p);
    return {e.q[0], e.v[0]};
}

/// Names of every built-in scheme (test parameters print as names).
inline std::vector<std::string> builtin_scheme_names() {
    std::vector<std::string> names;
    for (const sim::SchemePtr& s : sim::builtin_schemes()) names.push_back(s->info().name);
    return names;
}

/// A test-name-safe version of a scheme name.
inline std::string test_name(std::string name) {
    std::replace(name.begin(), name.end(), '-', '_');
    return name;
}

/// Test-name generator for scheme-name parameters.
inline std::string scheme_param_name(const ::testing::TestParamInfo<std::string>& info) {
    return test_name(info.param);
}

/// The message of the InvalidInput that `f` throws.
template <class F>
std::string error_of(F&& f) {
    try {
        f();
    } catch (const InvalidInput& e) {
        return e.what();
    }
    return "(no InvalidInput thrown)";
}

/// |a - b| <= ulps * eps * max(|a|, |b|, floor).
inline bool within_ulps(double a, double b, double ulps, double floor = 1.0) {
    const double scale = std::max({std::abs(a), std::abs(b), floor});
    return std::abs(a - b) <= ulps * std::numeric_limits<double>::epsilon() * scale;
}

}  // namespace phasespace::test

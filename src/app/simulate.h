#pragma once
// `phasespace simulate`: springs stepped under schemes, samples written as CSV.

#include <cstdint>
#include <string>
#include <vector>

namespace phasespace::app {

/// The command line of `simulate`, with our default spring (m = 1, k = 100) and dt as defaults.
struct SimulateOptions {
    std::string schemes = "lecture";
    std::string dt = "0.01";
    std::int64_t steps = 1000;
    std::string m = "1", k = "100", c = "0";
    double q0 = 1, v0 = 0;
    std::string ensemble = "single";
    std::int64_t every = 1;
    int threads = 0;
    std::string memory_budget = "2G";
    std::vector<std::string> budgets;  ///< --budget KEY=VALUE: work, memory, output
    std::string output = "-";
    std::string format;   ///< csv, npy or hdf5; "" = by the extension of `output`
    std::string springs;  ///< "A:B": a shard of the ensemble; "" = all
    bool no_header = false;
    std::string force = "linear";     ///< --force: a preset or an expression
    std::vector<std::string> params;  ///< --param NAME=VALUES
    double newton_tolerance = 1e-12;  ///< --newton-tolerance
    int newton_iterations = 50;       ///< --newton-iterations
};

/// Runs `simulate`; returns the exit code, throws on errors.
int run_simulate(const SimulateOptions& options);

}  // namespace phasespace::app

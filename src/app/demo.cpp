#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "app/commands.h"
#include "app/simulate.h"

namespace phasespace::app {
namespace {

struct DemoOptions {
    std::string output = "output";
};

int run_demo(const DemoOptions& o) {
    // Until the lecture figure set exists, the main job simulates the lecture's default
    // spring (m = 1, k = 100, dt = 0.01, q0 = 1, v0 = 0) under the notes' five schemes.
    SimulateOptions sim;
    sim.output = o.output + "/lecture-spring.csv";
    const int status = run_simulate(sim);
    std::cout << sim.output << "\n";
    return status;
}

}  // namespace

void add_demo_command(CLI::App& app, int& status) {
    auto o = std::make_shared<DemoOptions>();
    CLI::App* cmd = app.add_subcommand(
        "demo", "Run the main job: write the lecture set into the output folder, print the paths");
    cmd->add_option("--output,-o", o->output, "Folder to write into")->capture_default_str();
    cmd->callback([o, &status] { status = run_demo(*o); });
}

}  // namespace phasespace::app

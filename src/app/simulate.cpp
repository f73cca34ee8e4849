#include <CLI/CLI.hpp>

#include "app/commands.h"

namespace phasespace::app {
void add_simulate_command(CLI::App&, int&) {}
}  // namespace phasespace::app

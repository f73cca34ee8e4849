#pragma once
// Command-line options every rendering command shares.

#include "render/backend.h"

namespace CLI {
class App;
}

namespace phasespace::app {

/// Adds `--backend auto|osmesa|egl` to `command`, stored in `backend` (default: auto).
void add_backend_option(CLI::App& command, render::Backend& backend);

/// Adds `--samples 1|4` (multisampling of the framebuffer) to `command`, stored in `samples`.
void add_samples_option(CLI::App& command, int& samples);

}  // namespace phasespace::app

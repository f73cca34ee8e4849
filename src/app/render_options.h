#pragma once
// Command-line options every rendering command shares.

#include <optional>
#include <string>
#include <vector>

#include "render/backend.h"

namespace CLI {
class App;
}

namespace phasespace::app {

/// Adds `--backend auto|osmesa|egl` to `command`, stored in `backend` (default: auto).
void add_backend_option(CLI::App& command, render::Backend& backend);

/// Adds `--samples 1|4` (multisampling of the framebuffer) to `command`, stored in `samples`.
void add_samples_option(CLI::App& command, int& samples);

/// --width, --height, --scale, --theme: each stands for a figure.* scene override.
struct FigureFlags {
    std::optional<int> width, height;
    std::optional<float> scale;
    std::optional<std::string> theme;
};

/// Adds the four figure flags to `command`, stored in `flags`.
void add_figure_flags(CLI::App& command, FigureFlags& flags);

/// A --set override that a flag stands for, and the flag as the user typed it.
struct FlagOverride {
    std::string set, flag;
};

/// The overrides the given figure flags stand for, in flag order.
std::vector<FlagOverride> flag_overrides(const FigureFlags& flags);

/// "--set figure.width=100000: figure.width: ..." -> "--width: figure.width: ..." for the
/// overrides the flags made; other messages as they are.
std::string name_flags(const std::string& message, const std::vector<FlagOverride>& flags);

}  // namespace phasespace::app

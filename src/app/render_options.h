#pragma once
// Command-line options every rendering command shares.

#include <optional>
#include <string>
#include <vector>

#include "figure/render.h"
#include "render/backend.h"

namespace CLI {
class App;
}

namespace phasespace::app {

/// Adds `--backend auto|osmesa|egl` to `command`, stored in `backend` (default: auto).
void add_backend_option(CLI::App& command, render::Backend& backend);

/// Adds `--samples 1|4` (multisampling of the framebuffer) to `command`, stored in `samples`.
void add_samples_option(CLI::App& command, int& samples);

/// --font and --shader-dir: files that replace what the binary embeds, for every command that
/// renders.
struct AssetFlags {
    std::optional<std::string> font, shader_dir;
};

/// Adds --font and --shader-dir to `command`, stored in `flags`.
void add_asset_flags(CLI::App& command, AssetFlags& flags);

/// The overrides `flags` stand for; throws ReadError (exit code 3) when the shader folder
/// (--shader-dir, else $PHASESPACE_SHADER_DIR) is not a folder. A --font that cannot be read is
/// a ReadError too, when the SceneRenderer loads it.
figure::RenderOverrides render_overrides(const AssetFlags& flags);

/// Adds `--budget KEY=VALUE` (repeatable; work=N spring-steps, memory=SIZE, output=SIZE) to
/// `command`, stored in `budgets`.
void add_budget_option(CLI::App& command, std::vector<std::string>& budgets);

/// The --set overrides the --budget values stand for (scene::budget_override), appended to
/// `sets`.
void append_budget_overrides(const std::vector<std::string>& budgets,
                             std::vector<std::string>& sets);

/// --preset, --width, --height, --scale, --theme: each stands for figure.* scene overrides.
struct FigureFlags {
    std::optional<std::string> preset;  ///< beamer, paper-column, projector (figure_presets)
    std::optional<int> width, height;
    std::optional<float> scale;
    std::optional<std::string> theme;
};

/// A --preset: its name and the figure.size it stands for.
struct FigurePreset {
    const char* name;
    const char* size;
    const char* what;
};
inline constexpr FigurePreset figure_presets[] = {
    {"beamer", "12.8cm x 7.2cm", "a 16:9 beamer slide"},
    {"paper-column", "8.5cm x 6.375cm", "one column of a two-column paper, 4:3"},
    {"projector", "20in x 11.25in", "1920 x 1080 px"},
};

/// Adds the five figure flags to `command`, stored in `flags`.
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

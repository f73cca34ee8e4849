#pragma once
// `render` stopping on signals, and `render --watch`: re-rendering scenes when their files change.

#include <chrono>
#include <csignal>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/stop.h"
#include "figure/render.h"
#include "scene/scene.h"

namespace phasespace::app {

using core::Interrupted;
using core::StopSignals;

/// Renders `scene` into the file output_path(scene, output, single, format) names (a PNG, PDF
/// or SVG: figure::output_format), checking `stop` during the simulation and before the
/// drawing and the writing; returns the path written.
std::filesystem::path render_scene_file(figure::SceneRenderer& renderer, const scene::Scene& scene,
                                        const std::filesystem::path& output, bool single,
                                        const StopSignals& stop,
                                        std::optional<scene::Format> format = std::nullopt);

struct WatchParams {
    std::vector<std::filesystem::path> scenes;  ///< scene files
    std::vector<std::string> sets;              ///< --set overrides, applied at every load
    std::filesystem::path output = "output";    ///< as for render: a .png/.pdf/.svg or a folder
    std::optional<scene::Format> format;        ///< --format; none: by -o or figure.format
    figure::RenderOverrides
        overrides;  ///< watched too: a change reloads them and renders every scene
    /// quiet time after the last change before rendering: editors save in bursts of events
    std::chrono::milliseconds settle{50};
    /// rewrites an error message before it is printed (to name the flag an override came from)
    std::function<std::string(const std::string&)> message = [](const std::string& m) { return m; };
};

/// Renders every scene, then again each time its file is written in place or replaced (inotify
/// on the folders, filtered by name: IN_CLOSE_WRITE, IN_MOVED_TO, IN_CREATE), keeping the GL
/// context and shaders between renders. Prints one line per render on stdout and one per
/// error on stderr, and goes on. `renderer` is built with params.overrides. Returns
/// exit_code::ok when `stop` gets its signal; throws Error when the folders cannot be watched.
int watch_scenes(const WatchParams& params, figure::SceneRenderer& renderer,
                 const StopSignals& stop);

}  // namespace phasespace::app

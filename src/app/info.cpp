// `phasespace info`: the fingerprint of the renderer for bug reports and golden images.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "app/commands.h"
#include "app/render_options.h"
#include "core/error.h"
#include "render/canvas.h"
#include "render/shader_library.h"

namespace phasespace::app {

namespace {
struct InfoOptions {
    render::Backend backend = render::Backend::auto_;
    int samples = 1;
};

/// Creates a canvas with the options, renders one frame to prove it works, prints the facts.
int run_info(const InfoOptions& options) {
    // $PHASESPACE_SHADER_DIR checked as every rendering command checks it: the same line, code 3
    (void)render_overrides(AssetFlags{});
    render::RenderParams params;
    params.width = 16;
    params.height = 16;
    params.samples = options.samples;
    params.backend = options.backend;
    render::Canvas canvas(params);
    canvas.clear({0, 0, 0, 0});
    canvas.marker({8, 8}, {});
    (void)canvas.render();
    const render::GlInfo info = canvas.context().info();
    const render::ShaderLibrary shaders;  // where the canvas read its shaders from
    const std::string& fallback = canvas.context().fallback_reason();
    std::cout << "phasespace     " << PHASESPACE_VERSION << "\n"
              << "backend        " << canvas.context().backend_name()
              << (fallback.empty() ? "" : " (chosen by auto; " + fallback + ")") << "\n"
              << "GL_VERSION     " << info.version << "\n"
              << "GL_RENDERER    " << info.renderer << "\n"
              << "GLSL           " << info.glsl_version << "\n"
              << "max samples    " << info.max_samples << "\n"
              << "max size       " << info.max_renderbuffer_size << " (renderbuffer), "
              << info.max_texture_size << " (texture)\n"
              << "samples        " << canvas.samples() << "\n"
              << "shaders        "
              << (shaders.dir().empty() ? std::string("embedded") : shaders.dir().string()) << "\n";
    return exit_code::ok;
}
}  // namespace

void add_info_command(CLI::App& app, int& status) {
    const auto [command, options] = add_command<InfoOptions>(
        app, status, run_info, "info",
        "Print the GL backend, version, renderer and limits: the fingerprint that bug "
        "reports and golden images need");
    add_backend_option(*command, options->backend);
    add_samples_option(*command, options->samples);
}

}  // namespace phasespace::app

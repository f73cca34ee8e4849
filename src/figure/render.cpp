// Scenes rendered to images with one kept canvas (SceneRenderer), and where their PNGs go.
#include "figure/render.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "core/error.h"
#include "figure/density_stream.h"
#include "figure/scene_figure.h"
#include "io/png.h"
#include "plot/figure.h"

namespace phasespace::figure {

SceneRenderer::SceneRenderer(render::Backend backend, RenderOverrides overrides)
    : backend_(backend), overrides_(std::move(overrides)) {
    if (!overrides_.font.empty()) font_ = text::Font::load(overrides_.font);
}

void SceneRenderer::reload() {
    std::optional<text::Font> font;  // loaded first: a font that fails keeps the old one
    if (!overrides_.font.empty()) font = text::Font::load(overrides_.font);
    canvas_.reset();
    font_ = std::move(font);
}

int cpu_lines_min_segments(const scene::Scene& s) {
    // Orbits the scene draws (springs x schemes x dt values): at least this many, and its
    // opaque solid lines all go to the CPU line path, else all to GL. Decided for the whole
    // scene, not per batch of draws, and not from the run's length, so that a still, every
    // frame of its animation (which adds its lines piece by piece over a saved layer, and
    // equals the still of the scene stopped at the frame's time) and every shard draw each
    // line the same way, to the byte.
    constexpr std::size_t cpu_lines_scene_orbits = 200;
    // springs: every combination of initial state x m x k x c (counted, not built)
    const std::size_t orbits = scene::state_count(s) *
                               static_cast<std::size_t>(s.model.combinations()) *
                               s.sim.schemes.size() * s.sim.dt.size();
    return orbits >= cpu_lines_scene_orbits ? 0 : -1;
}

render::Canvas& SceneRenderer::canvas_for(const scene::Scene& s) {
    if (!canvas_ || scale_ != s.figure.scale || samples_ != s.figure.samples) {
        canvas_.reset();
        render::RenderParams p;
        p.width = s.figure.width;
        p.height = s.figure.height;
        p.scale = s.figure.scale;
        p.samples = s.figure.samples;
        p.backend = backend_;
        p.shader_dir = overrides_.shader_dir;
        canvas_.emplace(p);
        if (font_) canvas_->set_font(*font_);
        scale_ = s.figure.scale;
        samples_ = s.figure.samples;
    }
    canvas_->resize(s.figure.width, s.figure.height);
    canvas_->set_cpu_lines_min_segments(cpu_lines_min_segments(s));
    return *canvas_;
}

io::Image SceneRenderer::render(const scene::Scene& s, const StreamOptions& streamed) {
    if (!density_streams(s)) return render(s, simulate_scene(s));
    render::Canvas& canvas = canvas_for(s);
    const SceneFigure fig = streamed_scene_figure(s, canvas.font(), canvas.scale(), streamed);
    return render_figure(s, fig.figure);
}

io::Image SceneRenderer::render(const scene::Scene& s, const std::vector<sim::BatchRun>& runs) {
    const SceneFigure fig = build_scene_figure(s, runs);
    render::Canvas& canvas = canvas_for(s);
    layout_ =
        plot::draw_figure(fig.figure, scene_theme(s), canvas, s.figure.width, s.figure.height);
    return canvas.render();
}

io::Image SceneRenderer::render_figure(const scene::Scene& s, const plot::Figure& figure) {
    render::Canvas& canvas = canvas_for(s);
    layout_ = plot::draw_figure(figure, scene_theme(s), canvas, s.figure.width, s.figure.height);
    return canvas.render();
}

render::VectorPageStats SceneRenderer::render_page(const scene::Scene& s,
                                                   const std::vector<sim::BatchRun>& runs,
                                                   render::VectorDocument& document) {
    return page_of(s, build_scene_figure(s, runs).figure, document);
}

render::VectorPageStats SceneRenderer::render_page(const scene::Scene& s,
                                                   render::VectorDocument& document,
                                                   const StreamOptions& streamed) {
    if (!density_streams(s)) return render_page(s, simulate_scene(s), document);
    render::Canvas& recorder = recorder_for(s);
    const SceneFigure fig = streamed_scene_figure(s, recorder.font(), recorder.scale(), streamed);
    return page_of(s, fig.figure, document);
}

render::Canvas& SceneRenderer::recorder_for(const scene::Scene& s) {
    if (!recorder_ || recorder_->scale() != s.figure.scale) {
        render::RenderParams p;
        p.width = s.figure.width;
        p.height = s.figure.height;
        p.scale = s.figure.scale;
        p.record_only = true;
        recorder_.emplace(p);
        if (font_) recorder_->set_font(*font_);
    }
    recorder_->resize(s.figure.width, s.figure.height);
    return *recorder_;
}

render::VectorPageStats SceneRenderer::page_of(const scene::Scene& s, const plot::Figure& figure,
                                               render::VectorDocument& document) {
    recorder_for(s);
    layout_ =
        plot::draw_figure(figure, scene_theme(s), *recorder_, s.figure.width, s.figure.height);
    const std::array<double, 2> pt = page_size_pt(s);
    return document.add_page({recorder_->draw_list(), recorder_->font(), recorder_->width(),
                              recorder_->height(), pt[0], pt[1]});
}

std::array<double, 2> page_size_pt(const scene::Scene& s) {
    if (s.figure.size_pt) return *s.figure.size_pt;
    return {s.figure.width * 0.75, s.figure.height * 0.75};
}

std::optional<scene::Format> format_of(const std::filesystem::path& path) {
    const std::string ext = path.extension().string();
    if (ext == ".png") return scene::Format::png;
    if (ext == ".pdf") return scene::Format::pdf;
    if (ext == ".svg") return scene::Format::svg;
    return std::nullopt;
}

std::string extension_of(scene::Format format) {
    switch (format) {
        case scene::Format::pdf:
            return ".pdf";
        case scene::Format::svg:
            return ".svg";
        case scene::Format::png:
            break;
    }
    return ".png";
}

scene::Format output_format(const scene::Scene& s, const std::filesystem::path& dest,
                            std::optional<scene::Format> forced) {
    if (forced) return *forced;
    if (const auto f = format_of(dest)) return *f;
    return s.figure.format.value_or(scene::Format::png);
}

render::VectorParams vector_params(scene::Format format) {
    render::VectorParams p;
    p.format = format == scene::Format::svg ? render::VectorFormat::svg : render::VectorFormat::pdf;
    if (const char* epoch = std::getenv("SOURCE_DATE_EPOCH"); epoch && *epoch) {
        char* end = nullptr;
        errno = 0;
        const long long v = std::strtoll(epoch, &end, 10);
        if (*end != '\0' || errno != 0 || v < 0 || v > 253402300799LL) {
            std::string what = "SOURCE_DATE_EPOCH '";
            what += std::string(epoch).substr(0, 40);
            what += "': expected seconds since 1970-01-01 (an integer >= 0)";
            throw InvalidInput(what);
        }
        p.creation_time = v;
    }
    return p;
}

std::filesystem::path output_path(const scene::Scene& s, const std::filesystem::path& output,
                                  bool single, std::optional<scene::Format> format) {
    if (single && format_of(output)) return output;
    // a device or pipe (/dev/stdout, /dev/full, a FIFO) is written to, not made a folder
    std::error_code ec;
    const auto status = std::filesystem::status(output, ec);
    if (single && !ec && std::filesystem::exists(status) &&
        !std::filesystem::is_directory(status) &&
        (!std::filesystem::is_regular_file(status) || output.string().starts_with("/dev/"))) {
        return output;
    }
    std::string name = s.figure.output;
    if (name.empty()) {
        name = s.source.stem().string();
        name += extension_of(format.value_or(s.figure.format.value_or(scene::Format::png)));
    } else if (format && format_of(name) != format) {
        name = std::filesystem::path(name).replace_extension(extension_of(*format)).string();
    }
    return output / name;
}

}  // namespace phasespace::figure

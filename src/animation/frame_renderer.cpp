#include "animation/frame_renderer.h"
#include "core/check.h"

#include "figure/scene_figure.h"
#include "plot/figure.h"
#include "render/canvas.h"

namespace phasespace::animation {

FrameRenderer::FrameRenderer(figure::SceneRenderer& renderer, const scene::Scene& s)
    : renderer_(renderer), scene_(s), theme_(figure::scene_theme(s)) {}

void FrameRenderer::render(const std::vector<sim::BatchRun>& runs, io::Image* image,
                           figure::DensityStream* density) {
    figure::SceneFigure fig = figure::build_scene_figure(scene_, runs);
    if (density != nullptr) density->put_counts(fig.figure);
    render::Canvas& canvas = renderer_.canvas_for(scene_);
    const int w = scene_.figure.width, h = scene_.figure.height;
    bool pieces = false;
    for (const plot::Panel& p : fig.figure.panels)
        for (const plot::Series& ser : p.series) pieces |= ser.chunk >= 0;
    if (!pieces) {
        if (image == nullptr) return;
        plot::draw_figure(fig.figure, theme_, canvas, w, h);
        canvas.render_into(*image);
        return;
    }
    const int done = fig.finished_pieces;
    // the layer holds the under pass and the finished pieces, if the under pass is the same
    plot::draw_figure(fig.figure, theme_, canvas, w, h, {true, 0, 0, false});
    const std::uint64_t under = canvas.draws_hash();
    // the framebuffer is the layer but for drawn_, unless another draw used the canvas
    if (canvas.draws_done() != canvas_draws_) {
        drawn_ = {render::PixelRect{0, 0, canvas.width(), canvas.height()}};
        frame_valid_ = false;
    }
    bool whole = false;  // the layer drawn anew: the frame is read back whole
    std::vector<render::PixelRect> read = drawn_;  // where frame_ may differ from the end's
    const auto with = [](std::vector<render::PixelRect> a,
                         const std::vector<render::PixelRect>& b) {
        a.insert(a.end(), b.begin(), b.end());
        return a;
    };
    if (layer_pieces_ < 0 || !canvas.has_layer() || under != under_hash_ || done < layer_pieces_) {
        // samples_needed() lets the recording drop only samples of pieces the layer holds, so
        // a layer drawn anew needs every sample still held
        for ([[maybe_unused]] const sim::BatchRun& r : runs)
            PHASESPACE_CHECK(r.first_kept == 0);  // the orbit pieces to redraw were dropped
        plot::draw_figure(fig.figure, theme_, canvas, w, h, {true, 0, done, false});
        canvas.draw();
        canvas.save_layer();
        under_hash_ = under, layer_pieces_ = done;
        whole = true;
        drawn_.clear();
    } else if (done > layer_pieces_) {
        plot::draw_figure(fig.figure, theme_, canvas, w, h, {false, layer_pieces_, done, false});
        const std::vector<render::PixelRect> added = canvas.draws_rects();
        canvas.draw_over_layer(with(drawn_, added));  // the framebuffer is the new layer
        canvas.save_layer(added);
        layer_pieces_ = done;
        read = with(read, added);
        drawn_.clear();
    }
    canvas_draws_ = canvas.draws_done();
    if (image == nullptr) {
        frame_valid_ = false;  // frame_ no longer follows the framebuffer
        return;
    }
    plot::draw_figure(fig.figure, theme_, canvas, w, h, {false, done, 1 << 30, true});
    const std::vector<render::PixelRect> now = canvas.draws_rects();
    canvas.draw_over_layer(with(drawn_, now));
    canvas_draws_ = canvas.draws_done();
    drawn_ = now;
    if (whole || !frame_valid_ || frame_.width() != canvas.width() ||
        frame_.height() != canvas.height()) {
        canvas.read_into(frame_);
        frame_valid_ = true;
    } else {
        canvas.read_rects_into(frame_, with(read, now));
    }
    if (image->width() != frame_.width() || image->height() != frame_.height()) {
        *image = frame_;
    } else {
        std::copy(frame_.bytes().begin(), frame_.bytes().end(), image->bytes().begin());
    }
}

std::vector<std::size_t> FrameRenderer::samples_needed(
    const std::vector<sim::BatchRun>& runs) const {
    return figure::samples_needed_from(scene_, runs, layer_pieces_);
}

}  // namespace phasespace::animation

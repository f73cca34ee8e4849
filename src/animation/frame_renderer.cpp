#include "animation/frame_renderer.h"
#include "core/check.h"

#include <algorithm>
#include <cstdint>
#include <optional>
#include <unordered_map>

#include "figure/scene_figure.h"
#include "plot/figure.h"
#include "render/canvas.h"

namespace phasespace::animation {
namespace {

using render::DrawPrint;
using render::PixelRect;

/// At most this many rectangles are drawn anew per frame (each is a pass over all the draws
/// over the layer): beyond it, render::merge_rects merges the two whose union grows the least.
constexpr std::size_t kMaxPasses = 6;

/// Where the pixels of draws `now` over a layer can differ from those of draws `before` over
/// the same layer: the reach of every draw of one that the other does not have (by print).
/// None when the draws both have are not in the same order (their overlaps could differ).
std::optional<std::vector<PixelRect>> changed_between(const std::vector<DrawPrint>& before,
                                                      const std::vector<DrawPrint>& now) {
    std::unordered_map<std::uint64_t, int> in_before, in_now;
    for (const DrawPrint& p : before) ++in_before[p.hash];
    for (const DrawPrint& p : now) ++in_now[p.hash];
    std::vector<PixelRect> out;
    std::vector<std::uint64_t> kept_before, kept_now;
    // a print that both have as often is common; one that either has more often changes
    const auto walk =
        [&out](const std::vector<DrawPrint>& prints, std::unordered_map<std::uint64_t, int>& mine,
               std::unordered_map<std::uint64_t, int>& theirs, std::vector<std::uint64_t>& kept) {
            for (const DrawPrint& p : prints) {
                const auto t = theirs.find(p.hash);
                if (t != theirs.end() && t->second == mine[p.hash]) {
                    kept.push_back(p.hash);
                } else {
                    out.push_back(p.reach);
                }
            }
        };
    walk(before, in_before, in_now, kept_before);
    walk(now, in_now, in_before, kept_now);
    if (kept_before != kept_now) return std::nullopt;
    return out;
}

std::vector<PixelRect> with(std::vector<PixelRect> a, const std::vector<PixelRect>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

}  // namespace

FrameRenderer::FrameRenderer(figure::SceneRenderer& renderer, const scene::Scene& s)
    : renderer_(renderer), scene_(s), theme_(figure::scene_theme(s)) {}

void FrameRenderer::render(const std::vector<sim::BatchRun>& runs, io::Image* image,
                           figure::DensityStream* density) {
    std::vector<PixelRect> changed;
    changes_valid_ = false;  // frame_ goes on, but not as the frame render_changes() gave
    if (!draw(runs, image != nullptr, image, changed, density) || image == nullptr) return;
    if (image->width() != frame_.width() || image->height() != frame_.height()) {
        *image = frame_;
    } else {
        std::copy(frame_.bytes().begin(), frame_.bytes().end(), image->bytes().begin());
    }
}

const io::Image& FrameRenderer::render_changes(const std::vector<sim::BatchRun>& runs,
                                               std::vector<PixelRect>& changed,
                                               figure::DensityStream* density) {
    const bool valid = changes_valid_;
    changes_valid_ = false;
    if (!draw(runs, true, &frame_, changed, density)) {
        frame_valid_ = false;  // frame_ was drawn whole, not from the framebuffer's layer
        changed = {PixelRect{0, 0, frame_.width(), frame_.height()}};
        return frame_;
    }
    if (!valid) changed = {PixelRect{0, 0, frame_.width(), frame_.height()}};
    changes_valid_ = true;
    return frame_;
}

bool FrameRenderer::draw(const std::vector<sim::BatchRun>& runs, bool read, io::Image* image,
                         std::vector<PixelRect>& changed, figure::DensityStream* density) {
    figure::SceneFigure fig = figure::build_scene_figure(scene_, runs);
    if (density != nullptr) density->put_counts(fig.figure);
    render::Canvas& canvas = renderer_.canvas_for(scene_);
    const int w = scene_.figure.width, h = scene_.figure.height;
    bool pieces = false;
    for (const plot::Panel& p : fig.figure.panels)
        for (const plot::Series& ser : p.series) pieces |= ser.chunk >= 0;
    if (!pieces) {
        if (!read) return false;
        plot::draw_figure(fig.figure, theme_, canvas, w, h);
        canvas.render_into(*image);
        return false;
    }
    const int done = fig.finished_pieces;
    const PixelRect all{0, 0, canvas.width(), canvas.height()};
    // the layer holds the under pass and the finished pieces, if the under pass is the same
    plot::draw_figure(fig.figure, theme_, canvas, w, h, {true, 0, 0, false});
    const std::uint64_t under = canvas.draws_hash();
    // the framebuffer is the layer but for drawn_, unless another draw used the canvas
    if (canvas.draws_done() != canvas_draws_) {
        drawn_ = {all};
        frame_valid_ = false;
        top_valid_ = false;
    }
    bool whole = false;  // the layer drawn anew: the frame is read back whole
    std::vector<PixelRect> read_rects = drawn_;  // where frame_ may differ from the end's
    std::vector<PixelRect> added;                // where the layer changed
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
        top_valid_ = false;
    } else if (done > layer_pieces_) {
        plot::draw_figure(fig.figure, theme_, canvas, w, h, {false, layer_pieces_, done, false});
        added = canvas.draws_rects();
        // the pieces reach only `added`: the framebuffer there becomes the new layer; elsewhere
        // it keeps what it held (the new layer is the old one there)
        canvas.draw_over_layer(added);
        canvas.save_layer(added);
        layer_pieces_ = done;
        read_rects = with(read_rects, added);
    }
    canvas_draws_ = canvas.draws_done();
    if (!read) {
        frame_valid_ = false;  // frame_ no longer follows the framebuffer
        top_valid_ = false;    // nor does the framebuffer hold a top pass over all of the layer
        return true;
    }
    plot::draw_figure(fig.figure, theme_, canvas, w, h, {false, done, 1 << 30, true});
    const std::vector<PixelRect> now = canvas.draws_rects();
    std::vector<DrawPrint> prints = canvas.draw_prints();
    bool within = false;
    if (top_valid_ && !whole && frame_valid_) {
        // the framebuffer is the layer (changed in `added`) with the last frame's top over it:
        // only where the draws over the layer differ and where the layer changed is drawn anew
        if (std::optional<std::vector<PixelRect>> diff = changed_between(top_, prints)) {
            changed = render::merge_rects(with(std::move(*diff), added), kMaxPasses);
            within = canvas.draw_within(changed);
        }
    }
    if (!within) {
        canvas.draw_over_layer(with(drawn_, now));
        changed = with(read_rects, now);
    }
    canvas_draws_ = canvas.draws_done();
    drawn_ = now;
    top_ = std::move(prints);
    top_valid_ = true;
    if (whole || !frame_valid_ || frame_.width() != canvas.width() ||
        frame_.height() != canvas.height()) {
        canvas.read_into(frame_);
        frame_valid_ = true;
        changed = {all};
    } else {
        canvas.read_rects_into(frame_, changed);
    }
    return true;
}

std::vector<std::size_t> FrameRenderer::samples_needed(
    const std::vector<sim::BatchRun>& runs) const {
    return figure::samples_needed_from(scene_, runs, layer_pieces_);
}

}  // namespace phasespace::animation

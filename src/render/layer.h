#pragma once
// Internal: the saved layer of a Canvas (Canvas::save_layer, draw_over_layer). A copy of the
// framebuffer as a draw left it, colour, depth and stencil, with the depth-band and stencil
// counters it was drawn with: a later frame that starts from it continues those counters, so
// its pixels are those of one draw of the layer's draws followed by its own.

#include "render/gl_objects.h"

namespace phasespace::render {

/// Where the two-pass draws of a frame are: the depth bands and stencil values used so far.
struct DepthStencilCounters {
    int band = 0;
    int stencil_ref = 0;
};

class Layer {
  public:
    /// Copies `source` (width x height, `samples` samples: 1 or the MSAA count) into the layer,
    /// creating its storage on the first save after a drop().
    void save(const GladGLContext& gl, const gl::Framebuffer& source, int width, int height,
              int samples, DepthStencilCounters counters);
    /// As save(), copying only GL's rectangle [x0, x1) x [y0, y1) (rows bottom-up) of `source`
    /// into an existing layer of the same size.
    void save_rect(const GladGLContext& gl, const gl::Framebuffer& source, int x0, int y0, int x1,
                   int y1, DepthStencilCounters counters);
    /// Copies the layer into `target` and binds it; returns the counters saved with it.
    DepthStencilCounters restore(const GladGLContext& gl, const gl::Framebuffer& target, int width,
                                 int height) const;
    /// As restore(), copying only GL's rectangle [x0, x1) x [y0, y1) (rows bottom-up).
    DepthStencilCounters restore_rect(const GladGLContext& gl, const gl::Framebuffer& target,
                                      int x0, int y0, int x1, int y1) const;
    /// Forgets the layer (the framebuffer's size changed); its storage is made anew.
    void drop();
    bool saved() const { return saved_; }

  private:
    gl::Renderbuffer color_, depth_stencil_;
    gl::Framebuffer fbo_;
    bool saved_ = false;
    DepthStencilCounters counters_;
};

}  // namespace phasespace::render

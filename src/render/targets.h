#pragma once
// Internal: the offscreen targets a Canvas draws into, and reading a frame back from them.
// Without MSAA the colour target is a texture, so that the CPU line path can upload into it;
// with MSAA it is a multisample renderbuffer, resolved into a second framebuffer on read-back.
// Depth and stencil share one renderbuffer (the two-pass translucent and polygon draws).

#include "io/image.h"
#include "render/gl_objects.h"

namespace phasespace::render {

class RenderTargets {
  public:
    /// Makes the targets width x height with `samples` (1 or the MSAA count), re-creating them
    /// only when the size changed. Returns whether they were (re-)created (a saved layer of the
    /// old size is then stale). Throws InvalidInput below 1x1, Error beyond what the GL offers.
    bool ensure(const GladGLContext& gl, int width, int height, int samples);

    bool ready() const { return static_cast<bool>(fbo_); }
    int width() const { return width_; }
    int height() const { return height_; }
    /// The framebuffer every draw goes to.
    const gl::Framebuffer& framebuffer() const { return fbo_; }
    /// The colour texture, which exists without MSAA only.
    const gl::Texture& color_texture() const { return color_tex_; }

    /// Resolves MSAA, reads the pixels into `image` (resized to the targets), as top-down rows
    /// of straight (un-premultiplied) RGBA.
    void read_back(const GladGLContext& gl, io::Image& image) const;
    /// As read_back(), only the rows [y0, y1) and columns [x0, x1) of the image (top-down),
    /// into an image of the targets' size whose other pixels are left as they are.
    void read_back_rect(const GladGLContext& gl, io::Image& image, int x0, int y0, int x1,
                        int y1) const;

  private:
    int width_ = 0, height_ = 0;
    gl::Renderbuffer color_rb_, depth_stencil_rb_, resolve_rb_;
    gl::Texture color_tex_;
    gl::Framebuffer fbo_, resolve_fbo_;
};

}  // namespace phasespace::render

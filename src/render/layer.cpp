#include "render/layer.h"

namespace phasespace::render {

void Layer::save(const GladGLContext& gl, const gl::Framebuffer& source, int width, int height,
                 int samples, DepthStencilCounters counters) {
    const int w = width, h = height;
    if (!fbo_) {
        const int s = samples > 1 ? samples : 0;
        color_ = gl::Renderbuffer(gl);
        depth_stencil_ = gl::Renderbuffer(gl);
        fbo_ = gl::Framebuffer(gl);
        gl.NamedRenderbufferStorageMultisample(color_.id(), s, GL_RGBA8, w, h);
        gl.NamedRenderbufferStorageMultisample(depth_stencil_.id(), s, GL_DEPTH24_STENCIL8, w, h);
        gl.NamedFramebufferRenderbuffer(fbo_.id(), GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                        color_.id());
        gl.NamedFramebufferRenderbuffer(fbo_.id(), GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                                        depth_stencil_.id());
        gl::check_complete(gl, fbo_, "layer framebuffer");
    }
    gl.BlitNamedFramebuffer(source.id(), fbo_.id(), 0, 0, w, h, 0, 0, w, h,
                            GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT,
                            GL_NEAREST);
    gl::check_error(gl, "saving a layer");
    counters_ = counters;
    saved_ = true;
}

void Layer::save_rect(const GladGLContext& gl, const gl::Framebuffer& source, int x0, int y0,
                      int x1, int y1, DepthStencilCounters counters) {
    gl.BlitNamedFramebuffer(source.id(), fbo_.id(), x0, y0, x1, y1, x0, y0, x1, y1,
                            GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT,
                            GL_NEAREST);
    gl::check_error(gl, "saving a layer");
    counters_ = counters;
}

DepthStencilCounters Layer::restore_rect(const GladGLContext& gl, const gl::Framebuffer& target,
                                         int x0, int y0, int x1, int y1) const {
    gl.BlitNamedFramebuffer(fbo_.id(), target.id(), x0, y0, x1, y1, x0, y0, x1, y1,
                            GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT,
                            GL_NEAREST);
    gl::check_error(gl, "restoring a layer");
    gl.BindFramebuffer(GL_FRAMEBUFFER, target.id());
    return counters_;
}

DepthStencilCounters Layer::restore(const GladGLContext& gl, const gl::Framebuffer& target,
                                    int width, int height) const {
    const int w = width, h = height;
    gl.BlitNamedFramebuffer(fbo_.id(), target.id(), 0, 0, w, h, 0, 0, w, h,
                            GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT,
                            GL_NEAREST);
    gl::check_error(gl, "restoring a layer");
    gl.BindFramebuffer(GL_FRAMEBUFFER, target.id());
    return counters_;
}

void Layer::drop() {
    fbo_.reset();
    saved_ = false;
}

}  // namespace phasespace::render

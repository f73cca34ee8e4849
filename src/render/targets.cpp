#include "render/targets.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "core/check.h"
#include "core/error.h"

namespace phasespace::render {
namespace {

/// Swaps the rows of `image` end for end: GL's rows run bottom-up, images' top-down.
void flip_rows(io::Image& image) {
    std::uint8_t* px = image.bytes().data();
    const std::size_t row = static_cast<std::size_t>(image.width()) * 4;
    const int h = image.height();
    std::vector<std::uint8_t> tmp(row);
    for (int y = 0; y < h / 2; ++y) {
        std::uint8_t* top = px + static_cast<std::size_t>(y) * row;
        std::uint8_t* bottom = px + static_cast<std::size_t>(h - 1 - y) * row;
        std::copy(top, top + row, tmp.data());
        std::copy(bottom, bottom + row, top);
        std::copy(tmp.data(), tmp.data() + row, bottom);
    }
}

/// Premultiplied RGBA (what the "over" blending leaves) to straight RGBA, rounding to nearest,
/// for `n` pixels from `px`.
void unpremultiply_pixels(std::uint8_t* px, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
        std::uint8_t* p = px + i * 4;
        const unsigned alpha = p[3];
        if (alpha == 255) continue;
        if (alpha == 0) {
            p[0] = p[1] = p[2] = 0;
            continue;
        }
        for (int k = 0; k < 3; ++k) {
            const unsigned v = (p[k] * 255u + alpha / 2) / alpha;
            p[k] = static_cast<std::uint8_t>(std::min(v, 255u));
        }
    }
}

void unpremultiply(io::Image& image) {
    unpremultiply_pixels(image.bytes().data(), static_cast<std::size_t>(image.width()) *
                                                   static_cast<std::size_t>(image.height()));
}

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

}  // namespace

bool RenderTargets::ensure(const GladGLContext& gl, int w, int h, int samples) {
    if (w == width_ && h == height_ && fbo_) return false;
    if (w < 1 || h < 1) {
        throw InvalidInput("render size must be at least 1x1, not " + size_text(w, h));
    }
    GLint max_size = 0, max_samples = 0;
    gl.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
    gl.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
    if (w > max_size || h > max_size) {
        throw Error("render size " + size_text(w, h) + " exceeds this GL's maximum of " +
                    std::to_string(max_size));
    }
    if (samples > max_samples) {
        throw Error(std::to_string(samples) + " samples requested, this GL has " +
                    std::to_string(max_samples));
    }
    fbo_.reset();
    resolve_fbo_.reset();
    depth_stencil_rb_ = gl::Renderbuffer(gl);
    fbo_ = gl::Framebuffer(gl);
    const int s = samples > 1 ? samples : 0;
    if (s > 0) {
        color_tex_.reset();
        color_rb_ = gl::Renderbuffer(gl);
        gl.NamedRenderbufferStorageMultisample(color_rb_.id(), s, GL_RGBA8, w, h);
        gl.NamedFramebufferRenderbuffer(fbo_.id(), GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                        color_rb_.id());
    } else {
        color_rb_.reset();
        color_tex_ = gl::Texture(gl, GL_TEXTURE_2D);
        gl.TextureStorage2D(color_tex_.id(), 1, GL_RGBA8, w, h);
        gl.NamedFramebufferTexture(fbo_.id(), GL_COLOR_ATTACHMENT0, color_tex_.id(), 0);
    }
    gl.NamedRenderbufferStorageMultisample(depth_stencil_rb_.id(), s, GL_DEPTH24_STENCIL8, w, h);
    gl.NamedFramebufferRenderbuffer(fbo_.id(), GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                                    depth_stencil_rb_.id());
    gl::check_complete(gl, fbo_, "render framebuffer");
    if (s > 0) {
        resolve_rb_ = gl::Renderbuffer(gl);
        resolve_fbo_ = gl::Framebuffer(gl);
        gl.NamedRenderbufferStorage(resolve_rb_.id(), GL_RGBA8, w, h);
        gl.NamedFramebufferRenderbuffer(resolve_fbo_.id(), GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                        resolve_rb_.id());
        gl::check_complete(gl, resolve_fbo_, "resolve framebuffer");
    } else {
        resolve_rb_.reset();
    }
    gl::check_error(gl, "framebuffer " + size_text(w, h));
    width_ = w;
    height_ = h;
    return true;
}

void RenderTargets::read_back(const GladGLContext& gl, io::Image& image) const {
    const int w = width_, h = height_;
    GLuint source = fbo_.id();
    if (resolve_fbo_) {
        gl.BlitNamedFramebuffer(fbo_.id(), resolve_fbo_.id(), 0, 0, w, h, 0, 0, w, h,
                                GL_COLOR_BUFFER_BIT, GL_NEAREST);
        source = resolve_fbo_.id();
    }
    if (image.width() != w || image.height() != h) image = io::Image(w, h);
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, source);
    gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl.ReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, image.bytes().data());
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    gl::check_error(gl, "reading back the frame");
    flip_rows(image);
    unpremultiply(image);
}

void RenderTargets::read_back_rect(const GladGLContext& gl, io::Image& image, int x0, int y0,
                                   int x1, int y1) const {
    const int w = width_, h = height_;
    PHASESPACE_CHECK(image.width() == w && image.height() == h);
    x0 = std::clamp(x0, 0, w), x1 = std::clamp(x1, 0, w);
    y0 = std::clamp(y0, 0, h), y1 = std::clamp(y1, 0, h);
    if (x1 <= x0 || y1 <= y0) return;
    const int gl_y0 = h - y1, gl_y1 = h - y0;  // GL's rows run bottom-up
    GLuint source = fbo_.id();
    if (resolve_fbo_) {
        gl.BlitNamedFramebuffer(fbo_.id(), resolve_fbo_.id(), x0, gl_y0, x1, gl_y1, x0, gl_y0, x1,
                                gl_y1, GL_COLOR_BUFFER_BIT, GL_NEAREST);
        source = resolve_fbo_.id();
    }
    const auto rw = static_cast<std::size_t>(x1 - x0);
    const auto rh = static_cast<std::size_t>(y1 - y0);
    thread_local std::vector<std::uint8_t> rows;
    rows.resize(rw * rh * 4);
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, source);
    gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl.ReadPixels(x0, gl_y0, static_cast<GLsizei>(rw), static_cast<GLsizei>(rh), GL_RGBA,
                  GL_UNSIGNED_BYTE, rows.data());
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    gl::check_error(gl, "reading back the frame");
    std::uint8_t* px = image.bytes().data();
    const std::size_t stride = static_cast<std::size_t>(w) * 4;
    for (std::size_t r = 0; r < rh; ++r) {
        // GL row r (from the bottom of the rectangle) is image row y1 - 1 - r
        std::uint8_t* out =
            px + (static_cast<std::size_t>(y1) - 1 - r) * stride + static_cast<std::size_t>(x0) * 4;
        std::memcpy(out, rows.data() + r * rw * 4, rw * 4);
        unpremultiply_pixels(out, rw);
    }
}

}  // namespace phasespace::render

#include "render/gl_context.h"

#include <glad/gl.h>

#include <string>

#include "core/error.h"
#include "render/gl_loader.h"

namespace phasespace::render {

namespace {
std::string gl_string(const GladGLContext& gl, GLenum name) {
    const GLubyte* s = gl.GetString(name);
    return s != nullptr ? reinterpret_cast<const char*>(s) : "";
}
int gl_int(const GladGLContext& gl, GLenum name) {
    GLint value = 0;
    gl.GetIntegerv(name, &value);
    return value;
}
}  // namespace

GlInfo GlContext::info() {
    make_current();
    const GladGLContext& g = gl();
    GlInfo info;
    info.version = gl_string(g, GL_VERSION);
    info.renderer = gl_string(g, GL_RENDERER);
    info.glsl_version = gl_string(g, GL_SHADING_LANGUAGE_VERSION);
    info.max_samples = gl_int(g, GL_MAX_SAMPLES);
    info.max_renderbuffer_size = gl_int(g, GL_MAX_RENDERBUFFER_SIZE);
    info.max_texture_size = gl_int(g, GL_MAX_TEXTURE_SIZE);
    return info;
}

namespace {

std::unique_ptr<GlContext> create_backend_context(Backend backend, const ContextParams& params) {
    switch (backend) {
#ifdef PHASESPACE_HAVE_OSMESA
        case Backend::osmesa:
            return detail::create_osmesa_context(params);
#endif
#ifdef PHASESPACE_HAVE_EGL
        case Backend::egl:
            return detail::create_egl_context(params);
#endif
        default:
            break;
    }
    throw Error("GL backend '" + std::string(render::backend_name(backend)) +
                "' is not built into this phasespace");
}

}  // namespace

std::unique_ptr<GlContext> create_context(const ContextParams& params) {
    if (params.backend != Backend::auto_) return create_backend_context(params.backend, params);
    std::string reasons;  // of the backends whose libraries did not load, in order
    for (const Backend backend : {Backend::osmesa, Backend::egl}) {
        if (!backend_available(backend)) continue;
        try {
            std::unique_ptr<GlContext> context = create_backend_context(backend, params);
            context->fallback_reason_ = reasons;
            return context;
        } catch (const detail::LibraryUnavailable& e) {
            reasons += (reasons.empty() ? "" : "; ") + std::string(e.what());
        }
    }
    if (reasons.empty()) throw Error("no GL backend is built into this phasespace");
    throw Error(reasons);
}

}  // namespace phasespace::render

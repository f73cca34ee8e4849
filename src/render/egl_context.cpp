// The EGL backend: Mesa's surfaceless platform, a desktop-GL 4.5 core context made current
// without any surface (EGL_KHR_surfaceless_context); rendering goes into FBOs.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "core/error.h"
#include "render/gl_context.h"
#include "render/gl_loader.h"

namespace phasespace::render::detail {

namespace {

std::string egl_error() {
    const EGLint code = eglGetError();
    char hex[16];
    std::snprintf(hex, sizeof hex, "0x%04X", static_cast<unsigned>(code));
    return std::string("EGL error ") + hex;
}

bool has_extension(const char* list, const char* name) {
    if (list == nullptr) return false;
    const std::size_t n = std::strlen(name);
    for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
        const bool starts = p == list || p[-1] == ' ';
        const bool ends = p[n] == ' ' || p[n] == '\0';
        if (starts && ends) return true;
    }
    return false;
}

class EglContext final : public GlContext {
  public:
    explicit EglContext(const ContextParams&) {
        const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
        if (!has_extension(client, "EGL_MESA_platform_surfaceless")) {
            throw Error("egl: EGL_MESA_platform_surfaceless is not supported by this libEGL");
        }
        display_ =
            eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        if (display_ == EGL_NO_DISPLAY) {
            throw Error("egl: no surfaceless display (" + egl_error() + ")");
        }
        EGLint major = 0, minor = 0;
        if (!eglInitialize(display_, &major, &minor)) {
            throw Error("egl: eglInitialize failed (" + egl_error() + ")");
        }
        if (!has_extension(eglQueryString(display_, EGL_EXTENSIONS),
                           "EGL_KHR_surfaceless_context")) {
            throw Error("egl: EGL_KHR_surfaceless_context is not supported");
        }
        if (!eglBindAPI(EGL_OPENGL_API)) {
            throw Error("egl: desktop OpenGL is not available (" + egl_error() + ")");
        }
        // No surface is ever made: without a config if the display allows it, else any
        // config for desktop GL (pbuffer-capable, the only kind the surfaceless platform has).
        EGLConfig config = EGL_NO_CONFIG_KHR;
        if (!has_extension(eglQueryString(display_, EGL_EXTENSIONS), "EGL_KHR_no_config_context")) {
            const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE,
                                             EGL_PBUFFER_BIT, EGL_NONE};
            EGLint count = 0;
            if (!eglChooseConfig(display_, config_attribs, &config, 1, &count) || count < 1) {
                throw Error("egl: no EGL config for desktop OpenGL (" + egl_error() + ")");
            }
        }
        const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                          4,
                                          EGL_CONTEXT_MINOR_VERSION,
                                          5,
                                          EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                          EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                          EGL_NONE};
        context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attribs);
        if (context_ == EGL_NO_CONTEXT) {
            throw Error("egl: eglCreateContext failed to create an OpenGL 4.5 core context (" +
                        egl_error() + ")");
        }
        try {
            make_current();
            gl_ = load_gl(&eglGetProcAddress, "egl");
        } catch (...) {
            eglDestroyContext(display_, context_);
            throw;
        }
    }
    // The display is not terminated: Mesa shares one surfaceless display per process, so
    // eglTerminate would pull it from under every other EGL context still alive.
    ~EglContext() override {
        if (eglGetCurrentContext() == context_) {
            eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        }
        eglDestroyContext(display_, context_);
    }

    void make_current() override {
        if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
            throw Error("egl: eglMakeCurrent failed (" + egl_error() + ")");
        }
    }
    Backend backend() const override { return Backend::egl; }
    const GladGLContext& gl() const override { return *gl_; }

  private:
    EGLDisplay display_ = EGL_NO_DISPLAY;
    EGLContext context_ = EGL_NO_CONTEXT;
    GladTable gl_;
};

}  // namespace

std::unique_ptr<GlContext> create_egl_context(const ContextParams& params) {
    return std::make_unique<EglContext>(params);
}

}  // namespace phasespace::render::detail

// The EGL backend: Mesa's surfaceless platform, a desktop-GL 4.5 core context made current
// without any surface (EGL_KHR_surfaceless_context); rendering goes into FBOs. libEGL is opened
// with dlopen on the first context (see open_backend_library).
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

/// The EGL entry points phasespace calls, resolved from libEGL once.
struct EglApi {
    decltype(&eglGetError) get_error;
    decltype(&eglQueryString) query_string;
    decltype(&eglGetPlatformDisplay) get_platform_display;
    decltype(&eglInitialize) initialize;
    decltype(&eglBindAPI) bind_a_p_i;
    decltype(&eglChooseConfig) choose_config;
    decltype(&eglCreateContext) create_context;
    decltype(&eglDestroyContext) destroy_context;
    decltype(&eglGetCurrentContext) get_current_context;
    decltype(&eglMakeCurrent) make_current;
    decltype(&eglGetProcAddress) get_proc_address;
};

/// Loads libEGL on first use; throws Error "egl: cannot load ..." if it is not there (and tries
/// again on the next call).
const EglApi& egl() {
    static const EglApi api = [] {
        void* lib = open_backend_library("egl", {"libEGL.so.1", "libEGL.so"});
#define PHASESPACE_EGL_FN(name) backend_function<decltype(&name)>(lib, "egl", #name)
        return EglApi{
            PHASESPACE_EGL_FN(eglGetError),
            PHASESPACE_EGL_FN(eglQueryString),
            PHASESPACE_EGL_FN(eglGetPlatformDisplay),
            PHASESPACE_EGL_FN(eglInitialize),
            PHASESPACE_EGL_FN(eglBindAPI),
            PHASESPACE_EGL_FN(eglChooseConfig),
            PHASESPACE_EGL_FN(eglCreateContext),
            PHASESPACE_EGL_FN(eglDestroyContext),
            PHASESPACE_EGL_FN(eglGetCurrentContext),
            PHASESPACE_EGL_FN(eglMakeCurrent),
            PHASESPACE_EGL_FN(eglGetProcAddress),
        };
#undef PHASESPACE_EGL_FN
    }();
    return api;
}

std::string egl_error() {
    const EGLint code = egl().get_error();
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
        const char* client = egl().query_string(EGL_NO_DISPLAY, EGL_EXTENSIONS);
        if (!has_extension(client, "EGL_MESA_platform_surfaceless")) {
            throw Error("egl: EGL_MESA_platform_surfaceless is not supported by this libEGL");
        }
        display_ =
            egl().get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        if (display_ == EGL_NO_DISPLAY) {
            throw Error("egl: no surfaceless display (" + egl_error() + ")");
        }
        EGLint major = 0, minor = 0;
        if (!egl().initialize(display_, &major, &minor)) {
            throw Error("egl: eglInitialize failed (" + egl_error() + ")");
        }
        if (!has_extension(egl().query_string(display_, EGL_EXTENSIONS),
                           "EGL_KHR_surfaceless_context")) {
            throw Error("egl: EGL_KHR_surfaceless_context is not supported");
        }
        if (!egl().bind_a_p_i(EGL_OPENGL_API)) {
            throw Error("egl: desktop OpenGL is not available (" + egl_error() + ")");
        }
        // No surface is ever made: without a config if the display allows it, else any
        // config for desktop GL (pbuffer-capable, the only kind the surfaceless platform has).
        EGLConfig config = EGL_NO_CONFIG_KHR;
        if (!has_extension(egl().query_string(display_, EGL_EXTENSIONS),
                           "EGL_KHR_no_config_context")) {
            const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE,
                                             EGL_PBUFFER_BIT, EGL_NONE};
            EGLint count = 0;
            if (!egl().choose_config(display_, config_attribs, &config, 1, &count) || count < 1) {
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
        context_ = egl().create_context(display_, config, EGL_NO_CONTEXT, context_attribs);
        if (context_ == EGL_NO_CONTEXT) {
            throw Error("egl: eglCreateContext failed to create an OpenGL 4.5 core context (" +
                        egl_error() + ")");
        }
        try {
            make_current();
            gl_ = load_gl(egl().get_proc_address, "egl");
        } catch (...) {
            egl().destroy_context(display_, context_);
            throw;
        }
    }
    // The display is not terminated: Mesa shares one surfaceless display per process, so
    // eglTerminate would pull it from under every other EGL context still alive.
    ~EglContext() override {
        if (egl().get_current_context() == context_) {
            egl().make_current(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        }
        egl().destroy_context(display_, context_);
    }

    void make_current() override {
        if (!egl().make_current(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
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

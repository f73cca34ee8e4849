#pragma once
// An offscreen OpenGL 4.5 core context you hold: created by one of the backends, made current
// before use, released in its destructor. Rendering goes into framebuffer objects, never into
// the backend's default buffer.

#include <memory>
#include <string>

#include "render/backend.h"

struct GladGLContext;  // glad's per-context function table (generated, see CMakeLists.txt)

namespace phasespace::render {

/// The fingerprint of a context, for bug reports and golden images.
struct GlInfo {
    std::string version;       ///< GL_VERSION
    std::string renderer;      ///< GL_RENDERER
    std::string glsl_version;  ///< GL_SHADING_LANGUAGE_VERSION
    int max_samples = 0;       ///< GL_MAX_SAMPLES
    int max_renderbuffer_size = 0;
    int max_texture_size = 0;
};

/// Parameters of context creation.
struct ContextParams {
    Backend backend = Backend::auto_;
    int width = 16;  ///< size hint of the backend's own buffer (rendering uses FBOs)
    int height = 16;
};

class GlContext {
  public:
    GlContext() = default;
    GlContext(const GlContext&) = delete;
    GlContext& operator=(const GlContext&) = delete;
    virtual ~GlContext() = default;

    /// Makes this context current on the calling thread; throws Error if the backend refuses.
    virtual void make_current() = 0;
    /// The concrete backend (never auto_).
    virtual Backend backend() const = 0;
    /// The GL functions of this context; only valid while it is current.
    virtual const GladGLContext& gl() const = 0;

    /// The backend's name ("osmesa", "egl").
    std::string_view backend_name() const { return render::backend_name(backend()); }
    /// Version strings and limits; makes the context current.
    GlInfo info();
};

/// Creates a context with the given backend (auto_: OSMesa if built, else EGL) and makes it
/// current; throws Error with the backend's message if that fails.
std::unique_ptr<GlContext> create_context(const ContextParams& params = {});

}  // namespace phasespace::render

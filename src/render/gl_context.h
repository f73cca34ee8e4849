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
    /// Why Backend::auto_ passed over the backends it tried before this one (their libraries
    /// would not load), one line; empty when it did not.
    const std::string& fallback_reason() const { return fallback_reason_; }
    /// Version strings and limits; makes the context current.
    GlInfo info();

  private:
    friend std::unique_ptr<GlContext> create_context(const ContextParams& params);
    std::string fallback_reason_;
};

/// Creates a context with the given backend and makes it current; throws Error with the
/// backend's message if that fails. auto_ tries OSMesa, then EGL, each that was built: a backend
/// whose library cannot be loaded is passed over (see GlContext::fallback_reason), and when none
/// loads the error names every one's reason.
std::unique_ptr<GlContext> create_context(const ContextParams& params = {});

}  // namespace phasespace::render

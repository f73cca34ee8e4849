#pragma once
// Internal: loads glad's function table for the current context through a backend's getproc.

#include <memory>
#include <string_view>

struct GladGLContext;

namespace phasespace::render::detail {

using GlProc = void (*)();
using GetProcAddress = GlProc (*)(const char* name);

struct GladDeleter {
    void operator()(GladGLContext* gl) const;
};
using GladTable = std::unique_ptr<GladGLContext, GladDeleter>;

/// Loads the GL 4.5 core functions of the current context; throws Error naming `backend` if
/// the context is not 4.5 core.
GladTable load_gl(GetProcAddress get_proc, std::string_view backend);

}  // namespace phasespace::render::detail

namespace phasespace::render {
class GlContext;
struct ContextParams;
namespace detail {
std::unique_ptr<GlContext> create_osmesa_context(const ContextParams& params);
std::unique_ptr<GlContext> create_egl_context(const ContextParams& params);
}  // namespace detail
}  // namespace phasespace::render

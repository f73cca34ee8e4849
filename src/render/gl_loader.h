#pragma once
// Internal: loads glad's function table for the current context through a backend's getproc.

#include <initializer_list>
#include <memory>
#include <string_view>

#include "core/error.h"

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

namespace phasespace::render::detail {

/// A backend whose library cannot be loaded or lacks an entry point: `auto` tries the next one.
class LibraryUnavailable : public Error {
  public:
    using Error::Error;
};

/// A backend's shared library, opened with dlopen on first use (so that commands which never
/// render do not pay for loading and relocating the GL libraries) and kept open for the rest of
/// the process. Tries `sonames` in order; throws LibraryUnavailable "BACKEND: cannot load ..."
/// with dlerror's reason if none loads.
void* open_backend_library(std::string_view backend, std::initializer_list<const char*> sonames);

/// The address of `symbol` in `library` (from open_backend_library); throws LibraryUnavailable
/// naming the backend and the symbol if it is missing.
void* backend_symbol(void* library, std::string_view backend, const char* symbol);

/// `backend_symbol` cast to the type of the declared function `F` (use with decltype(&fn)).
template <class F>
F backend_function(void* library, std::string_view backend, const char* symbol) {
    return reinterpret_cast<F>(backend_symbol(library, backend, symbol));
}

}  // namespace phasespace::render::detail

namespace phasespace::render {
class GlContext;
struct ContextParams;
namespace detail {
std::unique_ptr<GlContext> create_osmesa_context(const ContextParams& params);
std::unique_ptr<GlContext> create_egl_context(const ContextParams& params);
}  // namespace detail
}  // namespace phasespace::render

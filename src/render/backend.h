#pragma once
// The GL context backends and their command-line names.

#include <array>
#include <string_view>

namespace phasespace::render {

/// Which library creates the offscreen GL context.
enum class Backend {
    auto_,   ///< OSMesa, else EGL: the first built backend whose library loads.
    osmesa,  ///< Mesa's OSMesa (OSMesaCreateContextAttribs, core 4.5).
    egl,     ///< EGL on the surfaceless platform (EGL_MESA_platform_surfaceless, core 4.5).
};

struct BackendName {
    Backend backend;
    std::string_view name;
};

/// The name table, in the order the command line lists them.
inline constexpr std::array<BackendName, 3> backend_names{{
    {Backend::auto_, "auto"},
    {Backend::osmesa, "osmesa"},
    {Backend::egl, "egl"},
}};

/// The command-line name of `backend` ("auto", "osmesa", "egl").
std::string_view backend_name(Backend backend);

/// The backend called `name`; throws InvalidInput listing the valid names otherwise.
Backend parse_backend(std::string_view name);

/// Whether this build contains `backend` (auto_ is available if any backend is).
bool backend_available(Backend backend);

/// The backend `auto_` tries first in this build; other values are returned unchanged.
Backend resolve_backend(Backend backend);

}  // namespace phasespace::render

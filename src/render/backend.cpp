#include "render/backend.h"

#include <string>

#include "core/error.h"

namespace phasespace::render {

std::string_view backend_name(Backend backend) {
    for (const auto& entry : backend_names) {
        if (entry.backend == backend) return entry.name;
    }
    return "unknown";
}

Backend parse_backend(std::string_view name) {
    std::string valid;
    for (const auto& entry : backend_names) {
        if (entry.name == name) return entry.backend;
        valid += valid.empty() ? "" : ", ";
        valid += entry.name;
    }
    throw InvalidInput("unknown GL backend '" + std::string(name) + "' (valid: " + valid + ")");
}

bool backend_available(Backend backend) {
    switch (backend) {
        case Backend::auto_:
            return backend_available(Backend::osmesa) || backend_available(Backend::egl);
        case Backend::osmesa:
#ifdef PHASESPACE_HAVE_OSMESA
            return true;
#else
            return false;
#endif
        case Backend::egl:
#ifdef PHASESPACE_HAVE_EGL
            return true;
#else
            return false;
#endif
    }
    return false;
}

Backend resolve_backend(Backend backend) {
    if (backend != Backend::auto_) return backend;
    return backend_available(Backend::osmesa) ? Backend::osmesa : Backend::egl;
}

}  // namespace phasespace::render

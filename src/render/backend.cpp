#include "render/backend.h"

#include <dlfcn.h>

#include <string>

#include "core/error.h"
#include "render/gl_loader.h"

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

namespace detail {

void* open_backend_library(std::string_view backend, std::initializer_list<const char*> sonames) {
    std::string reasons;
    for (const char* soname : sonames) {
        // RTLD_LOCAL: the GL entry points are reached through the backend's GetProcAddress
        // only. Never dlclose'd: Mesa keeps per-process state (and threads) behind it.
        if (void* library = ::dlopen(soname, RTLD_NOW | RTLD_LOCAL)) return library;
        const char* why = ::dlerror();
        reasons += reasons.empty() ? "" : "; ";
        reasons += why != nullptr ? why : soname;
    }
    std::string names;
    for (const char* soname : sonames) names += (names.empty() ? "" : " or ") + std::string(soname);
    throw LibraryUnavailable(std::string(backend) + ": cannot load " + names + " (" + reasons +
                             "); install it or choose another --backend");
}

void* backend_symbol(void* library, std::string_view backend, const char* symbol) {
    ::dlerror();
    void* address = ::dlsym(library, symbol);
    if (address == nullptr) {
        throw LibraryUnavailable(std::string(backend) + ": the loaded GL library has no " + symbol);
    }
    return address;
}

}  // namespace detail

}  // namespace phasespace::render

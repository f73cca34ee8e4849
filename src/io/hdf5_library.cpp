#define PHASESPACE_HDF5_LOADER
#include "io/hdf5_library.h"

#include <dlfcn.h>

#include <string>

#include "core/error.h"

#ifndef PHASESPACE_HDF5_SONAME
#error \
    "PHASESPACE_HDF5_SONAME: the soname of the HDF5 library the build found (src/io/CMakeLists.txt)"
#endif

namespace phasespace::io::hdf5 {
namespace {

Library load() {
    // RTLD_LOCAL: HDF5's symbols stay out of the global scope; never unloaded (its atexit
    // handlers run at exit)
    void* handle = dlopen(PHASESPACE_HDF5_SONAME, RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
    if (handle == nullptr) {
        const char* why = dlerror();
        throw Error(std::string("HDF5 cannot be loaded (") + PHASESPACE_HDF5_SONAME +
                    "): " + (why ? why : "unknown reason") +
                    "; install Debian's libhdf5-103-1 (scripts/setup.sh does)");
    }
    Library lib;
    const auto symbol = [&](const char* name) {
        void* p = dlsym(handle, name);
        if (p == nullptr)
            throw Error(std::string("HDF5 (") + PHASESPACE_HDF5_SONAME + ") has no " + name);
        return p;
    };
#define PHASESPACE_HDF5_LOAD(name) lib.name = reinterpret_cast<decltype(lib.name)>(symbol(#name));
    PHASESPACE_HDF5_FUNCTIONS(PHASESPACE_HDF5_LOAD)
#undef PHASESPACE_HDF5_LOAD
    // what a linked program's first H5F_ACC_* or H5T_* does: check the versions, initialise
    lib.H5check_version(H5_VERS_MAJOR, H5_VERS_MINOR, H5_VERS_RELEASE);
    if (lib.H5open() < 0)
        throw Error(std::string("HDF5 (") + PHASESPACE_HDF5_SONAME + ") did not start");
#define PHASESPACE_HDF5_LOAD(name) lib.name = *static_cast<const hid_t*>(symbol(#name));
    PHASESPACE_HDF5_GLOBALS(PHASESPACE_HDF5_LOAD)
#undef PHASESPACE_HDF5_LOAD
    return lib;
}

}  // namespace

const Library& library() {
    static const Library lib = load();  // thread-safe; a failed load is tried again next time
    return lib;
}

}  // namespace phasespace::io::hdf5

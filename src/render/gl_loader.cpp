#include "render/gl_loader.h"

#include <glad/gl.h>

#include <string>

#include "core/error.h"

namespace phasespace::render::detail {

void GladDeleter::operator()(GladGLContext* gl) const { delete gl; }

GladTable load_gl(GetProcAddress get_proc, std::string_view backend) {
    GladTable gl(new GladGLContext{});
    const int version = gladLoadGLContext(gl.get(), reinterpret_cast<GLADloadfunc>(get_proc));
    if (version == 0) {
        throw Error(std::string(backend) + ": could not load the OpenGL functions");
    }
    if (GLAD_VERSION_MAJOR(version) * 10 + GLAD_VERSION_MINOR(version) < 45) {
        throw Error(std::string(backend) + ": OpenGL 4.5 core is needed, the context is " +
                    std::to_string(GLAD_VERSION_MAJOR(version)) + "." +
                    std::to_string(GLAD_VERSION_MINOR(version)));
    }
    return gl;
}

}  // namespace phasespace::render::detail

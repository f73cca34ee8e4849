#include "render/gl_objects.h"

#include <cstdio>
#include <string>
#include <vector>

#include "core/error.h"

namespace phasespace::render::gl {

namespace {
/// The log on one line: lines joined with " | ", trailing blanks dropped.
std::string one_line(std::string log) {
    while (!log.empty() && (log.back() == '\n' || log.back() == ' ' || log.back() == '\0')) {
        log.pop_back();
    }
    std::string out;
    for (char c : log) {
        if (c == '\n') {
            out += " | ";
        } else if (c != '\r') {
            out += c;
        }
    }
    return out;
}
}  // namespace

Shader compile_shader(const GladGLContext& gl, GLenum type, std::string_view source,
                      std::string_view file_name) {
    Shader shader(gl, type);
    const char* text = source.data();
    const GLint length = static_cast<GLint>(source.size());
    gl.ShaderSource(shader.id(), 1, &text, &length);
    gl.CompileShader(shader.id());
    GLint ok = GL_FALSE;
    gl.GetShaderiv(shader.id(), GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
        GLint size = 0;
        gl.GetShaderiv(shader.id(), GL_INFO_LOG_LENGTH, &size);
        std::string log(static_cast<std::size_t>(size > 0 ? size : 1), '\0');
        gl.GetShaderInfoLog(shader.id(), static_cast<GLsizei>(log.size()), nullptr, log.data());
        throw Error(std::string(file_name) + ": GLSL compile error: " + one_line(log));
    }
    return shader;
}

Program link_program(const GladGLContext& gl, std::initializer_list<const Shader*> shaders,
                     std::string_view name) {
    Program program(gl);
    for (const Shader* s : shaders) gl.AttachShader(program.id(), s->id());
    gl.LinkProgram(program.id());
    for (const Shader* s : shaders) gl.DetachShader(program.id(), s->id());
    GLint ok = GL_FALSE;
    gl.GetProgramiv(program.id(), GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
        GLint size = 0;
        gl.GetProgramiv(program.id(), GL_INFO_LOG_LENGTH, &size);
        std::string log(static_cast<std::size_t>(size > 0 ? size : 1), '\0');
        gl.GetProgramInfoLog(program.id(), static_cast<GLsizei>(log.size()), nullptr, log.data());
        throw Error(std::string(name) + ": GLSL link error: " + one_line(log));
    }
    return program;
}

void check_error(const GladGLContext& gl, std::string_view what) {
    const GLenum code = gl.GetError();
    if (code != GL_NO_ERROR) {
        char hex[16];
        std::snprintf(hex, sizeof hex, "0x%04X", static_cast<unsigned>(code));
        throw Error(std::string(what) + ": GL error " + hex);
    }
}

void check_complete(const GladGLContext& gl, const Framebuffer& framebuffer,
                    std::string_view what) {
    const GLenum status = gl.CheckNamedFramebufferStatus(framebuffer.id(), GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
        throw Error(std::string(what) + " is incomplete (status " + std::to_string(status) + ")");
    }
}

}  // namespace phasespace::render::gl

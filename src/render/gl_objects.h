#pragma once
// Internal: RAII owners of GL object names (non-copyable, movable; deleted in the destructor,
// which must run while the owning context is current), and shader compilation.

#include <glad/gl.h>

#include <initializer_list>
#include <string_view>
#include <utility>

namespace phasespace::render::gl {

/// Owns one GL name of the kind `Kind` (which supplies create and destroy).
template <class Kind>
class Object {
  public:
    Object() = default;
    /// Creates a new name in the context `gl`; `args` go to Kind::create (e.g. a target).
    template <class... Args>
    explicit Object(const GladGLContext& gl, Args... args)
        : gl_(&gl), id_(Kind::create(gl, args...)) {}
    Object(const Object&) = delete;
    Object& operator=(const Object&) = delete;
    Object(Object&& other) noexcept : gl_(other.gl_), id_(std::exchange(other.id_, 0)) {}
    Object& operator=(Object&& other) noexcept {
        if (this != &other) {
            reset();
            gl_ = other.gl_;
            id_ = std::exchange(other.id_, 0);
        }
        return *this;
    }
    ~Object() { reset(); }

    /// The GL name (0 if empty).
    GLuint id() const { return id_; }
    explicit operator bool() const { return id_ != 0; }
    /// Deletes the name now.
    void reset() {
        if (id_ != 0) Kind::destroy(*gl_, id_);
        id_ = 0;
    }

  private:
    const GladGLContext* gl_ = nullptr;
    GLuint id_ = 0;
};

struct BufferKind {
    static GLuint create(const GladGLContext& gl) {
        GLuint id = 0;
        gl.CreateBuffers(1, &id);
        return id;
    }
    static void destroy(const GladGLContext& gl, GLuint id) { gl.DeleteBuffers(1, &id); }
};
struct VertexArrayKind {
    static GLuint create(const GladGLContext& gl) {
        GLuint id = 0;
        gl.CreateVertexArrays(1, &id);
        return id;
    }
    static void destroy(const GladGLContext& gl, GLuint id) { gl.DeleteVertexArrays(1, &id); }
};
struct TextureKind {
    static GLuint create(const GladGLContext& gl, GLenum target) {
        GLuint id = 0;
        gl.CreateTextures(target, 1, &id);
        return id;
    }
    static void destroy(const GladGLContext& gl, GLuint id) { gl.DeleteTextures(1, &id); }
};
struct FramebufferKind {
    static GLuint create(const GladGLContext& gl) {
        GLuint id = 0;
        gl.CreateFramebuffers(1, &id);
        return id;
    }
    static void destroy(const GladGLContext& gl, GLuint id) { gl.DeleteFramebuffers(1, &id); }
};
struct RenderbufferKind {
    static GLuint create(const GladGLContext& gl) {
        GLuint id = 0;
        gl.CreateRenderbuffers(1, &id);
        return id;
    }
    static void destroy(const GladGLContext& gl, GLuint id) { gl.DeleteRenderbuffers(1, &id); }
};
struct ShaderKind {
    static GLuint create(const GladGLContext& gl, GLenum type) { return gl.CreateShader(type); }
    static void destroy(const GladGLContext& gl, GLuint id) { gl.DeleteShader(id); }
};
struct ProgramKind {
    static GLuint create(const GladGLContext& gl) { return gl.CreateProgram(); }
    static void destroy(const GladGLContext& gl, GLuint id) { gl.DeleteProgram(id); }
};

using Buffer = Object<BufferKind>;
using VertexArray = Object<VertexArrayKind>;
using Texture = Object<TextureKind>;
using Framebuffer = Object<FramebufferKind>;
using Renderbuffer = Object<RenderbufferKind>;
using Shader = Object<ShaderKind>;
using Program = Object<ProgramKind>;

/// Compiles `source` as a shader of `type`; throws Error "<file_name>: ..." with the GLSL log.
Shader compile_shader(const GladGLContext& gl, GLenum type, std::string_view source,
                      std::string_view file_name);

/// Links the shaders into a program; throws Error "<name>: ..." with the link log.
Program link_program(const GladGLContext& gl, std::initializer_list<const Shader*> shaders,
                     std::string_view name);

/// Throws Error "<what>: GL error 0x...." if the context has a pending error.
void check_error(const GladGLContext& gl, std::string_view what);

/// Throws Error "<what> is incomplete (status N)" unless `framebuffer` is complete.
void check_complete(const GladGLContext& gl, const Framebuffer& framebuffer, std::string_view what);

}  // namespace phasespace::render::gl

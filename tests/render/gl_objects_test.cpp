#include <gtest/gtest.h>

#include <type_traits>
#include <utility>

#include "core/error.h"
#include "render/gl_context.h"
#include "render/gl_objects.h"

namespace phasespace::render {
namespace {

TEST(GlObjects, OwnTheirNameUntilDestroyedAndMoveOwnership) {
    auto context = create_context();
    const GladGLContext& gl = context->gl();
    GLuint id = 0;
    {
        gl::Buffer a(gl);
        id = a.id();
        ASSERT_NE(id, 0u);
        EXPECT_TRUE(gl.IsBuffer(id));
        gl::Buffer b(std::move(a));
        EXPECT_EQ(a.id(), 0u);  // NOLINT(bugprone-use-after-move): moved-from is empty
        EXPECT_EQ(b.id(), id);
        gl::Buffer c;
        c = std::move(b);
        EXPECT_EQ(c.id(), id);
        EXPECT_TRUE(gl.IsBuffer(id));
    }
    EXPECT_FALSE(gl.IsBuffer(id));  // deleted exactly when its last owner went

    gl::Texture t(gl, GL_TEXTURE_2D);
    gl::Framebuffer f(gl);
    gl::Renderbuffer r(gl);
    gl::VertexArray v(gl);
    gl::Program p(gl);
    gl::Shader s(gl, GL_FRAGMENT_SHADER);
    EXPECT_TRUE(gl.IsTexture(t.id()) && gl.IsFramebuffer(f.id()) && gl.IsRenderbuffer(r.id()) &&
                gl.IsVertexArray(v.id()) && gl.IsProgram(p.id()) && gl.IsShader(s.id()));
    const GLuint tid = t.id();
    t.reset();
    EXPECT_FALSE(gl.IsTexture(tid));
    EXPECT_EQ(t.id(), 0u);
    static_assert(!std::is_copy_constructible_v<gl::Buffer>);
    static_assert(!std::is_copy_assignable_v<gl::Program>);
    static_assert(std::is_nothrow_move_constructible_v<gl::Framebuffer>);
}

TEST(GlObjects, ACompileErrorNamesTheFileAndQuotesTheLog) {
    auto context = create_context();
    try {
        (void)gl::compile_shader(context->gl(), GL_VERTEX_SHADER,
                                 "#version 450 core\nvoid main() { gl_Position = nope; }\n",
                                 "broken.vert");
        FAIL() << "no error";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind("broken.vert: GLSL compile error: ", 0), 0u) << what;
        EXPECT_NE(what.find("nope"), std::string::npos) << what;
    }
}

}  // namespace
}  // namespace phasespace::render

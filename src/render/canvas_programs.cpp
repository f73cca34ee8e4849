#include "render/canvas_programs.h"

#include <string>

namespace phasespace::render {

namespace {

/// `source` with "#define <define> 1" after its first line (the #version).
std::string with_define(std::string source, std::string_view define) {
    const std::size_t eol = source.find('\n');
    const std::size_t at = eol == std::string::npos ? source.size() : eol + 1;
    source.insert(at, "#define " + std::string(define) + " 1\n");
    return source;
}

}  // namespace

CanvasPrograms build_canvas_programs(const GladGLContext& gl, const ShaderLibrary& library,
                                     float aa_margin) {
    auto files = [&](std::initializer_list<const char*> names) {
        std::string joined;
        for (const char* n : names)
            joined += joined.empty() ? library.origin(n) : " + " + std::string(n);
        return joined;
    };
    auto compile = [&](GLenum type, const std::string& file, std::string_view define = {}) {
        std::string source = library.source(file);
        if (!define.empty()) source = with_define(std::move(source), define);
        return gl::compile_shader(gl, type, source, library.origin(file));
    };
    CanvasPrograms p;
    {
        const gl::Shader vert = compile(GL_VERTEX_SHADER, "polyline.vert");
        const gl::Shader geom = compile(GL_GEOMETRY_SHADER, "polyline.geom");
        const gl::Shader frag = compile(GL_FRAGMENT_SHADER, "polyline.frag");
        const gl::Shader frag_depth =
            compile(GL_FRAGMENT_SHADER, "polyline.frag", "PHASESPACE_DEPTH");
        const gl::Shader geom_solid =
            compile(GL_GEOMETRY_SHADER, "polyline.geom", "PHASESPACE_SOLID");
        const gl::Shader frag_solid =
            compile(GL_FRAGMENT_SHADER, "polyline.frag", "PHASESPACE_SOLID");
        const std::string names = files({"polyline.vert", "polyline.geom", "polyline.frag"});
        p.line = gl::link_program(gl, {&vert, &geom, &frag}, names);
        p.line_solid =
            gl::link_program(gl, {&vert, &geom_solid, &frag_solid}, names + " (solid variant)");
        p.line_depth =
            gl::link_program(gl, {&vert, &geom, &frag_depth}, names + " (depth variant)");
    }
    {
        const gl::Shader vert = compile(GL_VERTEX_SHADER, "marker.vert");
        const gl::Shader geom = compile(GL_GEOMETRY_SHADER, "marker.geom");
        const gl::Shader frag = compile(GL_FRAGMENT_SHADER, "marker.frag");
        p.marker = gl::link_program(gl, {&vert, &geom, &frag},
                                    files({"marker.vert", "marker.geom", "marker.frag"}));
    }
    {
        const gl::Shader vert = compile(GL_VERTEX_SHADER, "fill.vert");
        const gl::Shader frag = compile(GL_FRAGMENT_SHADER, "fill.frag");
        p.fill = gl::link_program(gl, {&vert, &frag}, files({"fill.vert", "fill.frag"}));
    }
    {
        const gl::Shader vert = compile(GL_VERTEX_SHADER, "text.vert");
        const gl::Shader frag = compile(GL_FRAGMENT_SHADER, "text.frag");
        p.text = gl::link_program(gl, {&vert, &frag}, "text shaders");
        set_uniform(gl, p.text, "u_atlas", 0);
    }
    {
        const gl::Shader vert = compile(GL_VERTEX_SHADER, "image.vert");
        const gl::Shader frag = compile(GL_FRAGMENT_SHADER, "image.frag");
        p.image = gl::link_program(gl, {&vert, &frag}, files({"image.vert", "image.frag"}));
        set_uniform(gl, p.image, "u_image", 0);
    }
    for (const gl::Program* program : {&p.line, &p.line_solid, &p.line_depth, &p.marker}) {
        set_uniform(gl, *program, "u_margin", aa_margin);
    }
    return p;
}

void set_uniform(const GladGLContext& gl, const gl::Program& program, const char* name,
                 float value) {
    gl.ProgramUniform1f(program.id(), gl.GetUniformLocation(program.id(), name), value);
}
void set_uniform(const GladGLContext& gl, const gl::Program& program, const char* name, int value) {
    gl.ProgramUniform1i(program.id(), gl.GetUniformLocation(program.id(), name), value);
}
void set_uniform(const GladGLContext& gl, const gl::Program& program, const char* name,
                 glm::vec2 value) {
    gl.ProgramUniform2f(program.id(), gl.GetUniformLocation(program.id(), name), value.x, value.y);
}
void set_uniform(const GladGLContext& gl, const gl::Program& program, const char* name,
                 glm::vec4 value) {
    gl.ProgramUniform4f(program.id(), gl.GetUniformLocation(program.id(), name), value.x, value.y,
                        value.z, value.w);
}

}  // namespace phasespace::render

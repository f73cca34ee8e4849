#pragma once
// Internal: the GL programs a Canvas draws with, built from a ShaderLibrary, and uniform
// setters by name.

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "render/gl_objects.h"
#include "render/shader_library.h"

namespace phasespace::render {

struct CanvasPrograms {
    gl::Program line;        ///< polyline.* (dashes, caps; u_mode 0)
    gl::Program line_solid;  ///< polyline.* with PHASESPACE_SOLID: no dashes, round caps
    gl::Program line_depth;  ///< polyline.* with PHASESPACE_DEPTH: the two-pass draws
    gl::Program marker;
    gl::Program fill;
    gl::Program text;
    gl::Program image;  ///< image.*: a texture over a rectangle, nearest filtering
};

/// Compiles and links the programs (errors name the files: "<dir>/polyline.vert +
/// polyline.geom + polyline.frag"); `aa_margin` (px) is how far past a shape's edge its quad
/// reaches.
CanvasPrograms build_canvas_programs(const GladGLContext& gl, const ShaderLibrary& library,
                                     float aa_margin);

void set_uniform(const GladGLContext& gl, const gl::Program& program, const char* name,
                 float value);
void set_uniform(const GladGLContext& gl, const gl::Program& program, const char* name, int value);
void set_uniform(const GladGLContext& gl, const gl::Program& program, const char* name,
                 glm::vec2 value);
void set_uniform(const GladGLContext& gl, const gl::Program& program, const char* name,
                 glm::vec4 value);

}  // namespace phasespace::render

#version 450 core
// Glyph quads (two triangles each) in output pixels, with atlas coordinates.

layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec2 a_uv;
layout(location = 2) in vec4 a_color;       // straight alpha
layout(location = 3) in float a_px_per_unit;  // Font::sdf_px_per_unit at this size

uniform vec2 u_viewport;

out vec2 v_uv;
flat out vec4 v_color;
flat out float v_px_per_unit;

void main() {
    v_uv = a_uv;
    v_color = a_color;
    v_px_per_unit = a_px_per_unit;
    gl_Position =
        vec4(2.0 * a_pos.x / u_viewport.x - 1.0, 1.0 - 2.0 * a_pos.y / u_viewport.y, 0.0, 1.0);
}

#version 450 core
// Polygon fan and cover quads, in output pixels.

layout(location = 0) in vec2 a_pos;

uniform vec2 u_viewport;

void main() {
    gl_Position =
        vec4(2.0 * a_pos.x / u_viewport.x - 1.0, 1.0 - 2.0 * a_pos.y / u_viewport.y, 0.0, 1.0);
}

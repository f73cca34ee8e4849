#version 450 core
// An image's quad, u_lo .. u_hi in output pixels, made from the vertex index (a strip of 4).

uniform vec2 u_viewport;
uniform vec2 u_lo;
uniform vec2 u_hi;

out vec2 v_uv;

void main() {
    vec2 corner = vec2(gl_VertexID & 1, gl_VertexID >> 1);
    vec2 pos = mix(u_lo, u_hi, corner);
    v_uv = corner;  // v 0 is the image's top row, as the texture's row 0
    gl_Position = vec4(2.0 * pos.x / u_viewport.x - 1.0, 1.0 - 2.0 * pos.y / u_viewport.y, 0.0, 1.0);
}

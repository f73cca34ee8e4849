#version 450 core
// Expands each segment of a line strip into a quad around its capsule (the segment swept by
// a disc of the half width, plus an antialiasing margin), in the segment's own frame.

layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;

in Vertex {
    vec2 pos;
    vec4 color;
    float arc;
    vec3 style;
}
v_in[];

uniform vec2 u_viewport;  // output size, px
uniform float u_margin;   // antialiasing margin around the capsule, px

out vec2 g_local;          // (along the segment from its start, across it), px
flat out float g_length;   // segment length, px
flat out float g_half;     // half line width, px
flat out vec4 g_color0;    // colour at the start
flat out vec4 g_color1;    // colour at the end
flat out vec3 g_dash;      // arc length at the start, dash, gap

vec4 to_clip(vec2 p) {
    return vec4(2.0 * p.x / u_viewport.x - 1.0, 1.0 - 2.0 * p.y / u_viewport.y, 0.0, 1.0);
}

void corner(vec2 origin, vec2 t, vec2 n, vec2 local, float len) {
    g_local = local;
    g_length = len;
    g_half = v_in[0].style.x;
    g_color0 = v_in[0].color;
    g_color1 = v_in[1].color;
    g_dash = vec3(v_in[0].arc, v_in[0].style.y, v_in[0].style.z);
    gl_Position = to_clip(origin + t * local.x + n * local.y);
    EmitVertex();
}

void main() {
    vec2 a = v_in[0].pos;
    vec2 d = v_in[1].pos - a;
    float len = length(d);
    vec2 t = len > 0.0 ? d / len : vec2(1.0, 0.0);
    vec2 n = vec2(-t.y, t.x);
    float r = v_in[0].style.x + u_margin;
    corner(a, t, n, vec2(-r, -r), len);
    corner(a, t, n, vec2(-r, r), len);
    corner(a, t, n, vec2(len + r, -r), len);
    corner(a, t, n, vec2(len + r, r), len);
    EndPrimitive();
}

#version 450 core
// Expands a marker into the quad around its shape, outline and antialiasing margin.

layout(points) in;
layout(triangle_strip, max_vertices = 4) out;

in Marker {
    vec2 center;
    vec2 half_size;
    vec4 fill;
    vec4 outline;
    float outline_width;
    float shape;
}
v_in[];

uniform vec2 u_viewport;
uniform float u_margin;

out vec2 g_local;  // position relative to the centre, px
flat out vec2 g_half;
flat out vec4 g_fill;
flat out vec4 g_outline;
flat out float g_outline_width;
flat out int g_shape;

void corner(vec2 local) {
    g_local = local;
    g_half = v_in[0].half_size;
    g_fill = v_in[0].fill;
    g_outline = v_in[0].outline;
    g_outline_width = v_in[0].outline_width;
    g_shape = int(v_in[0].shape + 0.5);
    vec2 p = v_in[0].center + local;
    gl_Position = vec4(2.0 * p.x / u_viewport.x - 1.0, 1.0 - 2.0 * p.y / u_viewport.y, 0.0, 1.0);
    EmitVertex();
}

void main() {
    vec2 r = v_in[0].half_size + vec2(0.5 * v_in[0].outline_width + u_margin);
    corner(vec2(-r.x, -r.y));
    corner(vec2(r.x, -r.y));
    corner(vec2(-r.x, r.y));
    corner(vec2(r.x, r.y));
    EndPrimitive();
}

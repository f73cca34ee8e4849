#version 450 core
// Polyline vertices in output pixels (origin top-left, y down); see polyline.geom.

layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec4 a_color;  // straight alpha
layout(location = 2) in float a_arc;   // arc length from the polyline's start, px
layout(location = 3) in vec4 a_style;  // half width, dash, gap (px), cap (0 round, 1 butt,
                                       // 2 square)

out Vertex {
    vec2 pos;
    vec4 color;
    float arc;
    vec4 style;
}
v_out;

void main() {
    v_out.pos = a_pos;
    v_out.color = a_color;
    v_out.arc = a_arc;
    v_out.style = a_style;
}

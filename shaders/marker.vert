#version 450 core
// One marker or axis-aligned rectangle per vertex; see marker.geom.

layout(location = 0) in vec2 a_center;   // px
layout(location = 1) in vec2 a_half;     // half extents, px
layout(location = 2) in vec4 a_fill;     // straight alpha
layout(location = 3) in vec4 a_outline;  // straight alpha
layout(location = 4) in float a_outline_width;
layout(location = 5) in float a_shape;   // 0 disc, 1 square, 2 diamond, 3 plus, 4 cross

out Marker {
    vec2 center;
    vec2 half_size;
    vec4 fill;
    vec4 outline;
    float outline_width;
    float shape;
}
v_out;

void main() {
    v_out.center = a_center;
    v_out.half_size = a_half;
    v_out.fill = a_fill;
    v_out.outline = a_outline;
    v_out.outline_width = a_outline_width;
    v_out.shape = a_shape;
}

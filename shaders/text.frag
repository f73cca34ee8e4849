#version 450 core
// Signed-distance-field text: coverage = clamp(0.5 + (d - edge) * px_per_unit, 0, 1).

in vec2 v_uv;
flat in vec4 v_color;
flat in float v_px_per_unit;

uniform sampler2D u_atlas;  // R8 distance field
uniform float u_edge;       // atlas value on the outline

layout(location = 0) out vec4 o_color;

void main() {
    float d = texture(u_atlas, v_uv).r;
    float coverage = clamp(0.5 + (d - u_edge) * v_px_per_unit, 0.0, 1.0);
    float a = v_color.a * coverage;
    if (a <= 0.0) discard;
    o_color = vec4(v_color.rgb * a, a);
}

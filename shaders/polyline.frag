#version 450 core
// Analytic antialiasing: coverage of the pixel (a 1 px box across the line) by the capsule
// of one segment, times the dash pattern along the arc length. Output is premultiplied.
//
// Modes: 0 colour; 1 translucent polyline (two passes: depth pass keeps the maximum
// coverage per pixel in the depth buffer, colour pass draws only that fragment); 2 polygon
// edge fringe (coverage from the distance to the nearest edge, inside or outside).
// PHASESPACE_SOLID: mode 0 for solid lines with round caps and joins only; the same arithmetic
// as mode 0 without the cap and dash terms (which are 1 for such lines), so the same pixels.

#ifdef PHASESPACE_SOLID
in vec4 g_local;  // along, across (px); segment length, half line width
flat in uvec2 g_colors;

layout(location = 0) out vec4 o_color;

void main() {
    float g_length = g_local.z;
    float g_half = g_local.w;
    float along = clamp(g_local.x, 0.0, g_length);
    float u = g_local.x;
    float cu = u;
    cu = max(cu, 0.0);
    cu = min(cu, g_length);
    float d = length(vec2(u - cu, g_local.y));
    float coverage = max(0.0, min(d + 0.5, g_half) - max(d - 0.5, -g_half));
    if (coverage <= 0.0) discard;
    vec4 c = mix(unpackUnorm4x8(g_colors.x), unpackUnorm4x8(g_colors.y), g_length > 0.0 ? along / g_length : 0.0);
    float a = c.a * coverage;
    o_color = vec4(c.rgb * a, a);
}
#else

in vec2 g_local;
flat in vec4 g_segment;
flat in float g_gap;
flat in uvec2 g_colors;
flat in vec2 g_caps;

uniform int u_mode;
uniform float u_depth_top;  // top of this draw's depth band, in 24-bit depth units
uniform bool u_inside;      // mode 2: fragments inside the polygon (else outside)

layout(location = 0) out vec4 o_color;

void main() {
    float g_length = g_segment.x;
    float g_half = g_segment.y;
    vec3 g_dash = vec3(g_segment.z, g_segment.w, g_gap);
    float along = clamp(g_local.x, 0.0, g_length);
    float dist = length(vec2(g_local.x - along, g_local.y));
    float coverage;
    float depth_level;
    if (u_mode == 2) {
        if (dist >= 1.0) discard;
        coverage = clamp(u_inside ? 0.5 + dist : 0.5 - dist, 0.0, 1.0);
        depth_level = 255.0 - floor(dist * 255.0 + 0.5);
    } else {
        // Butt / square ends cut the line across (a 1 px box along it); round ends and joins
        // are the distance to the end point.
        float u = g_local.x;
        float cu = u;
        if (g_caps.x < 0.0) cu = max(cu, 0.0);
        if (g_caps.y < 0.0) cu = min(cu, g_length);
        float d = length(vec2(u - cu, g_local.y));
        coverage = max(0.0, min(d + 0.5, g_half) - max(d - 0.5, -g_half));
        if (g_caps.x >= 0.0) coverage *= clamp(g_caps.x + 0.5 + u, 0.0, 1.0);
        if (g_caps.y >= 0.0) coverage *= clamp(g_caps.y + 0.5 - (u - g_length), 0.0, 1.0);
        float period = g_dash.y + g_dash.z;
        if (g_dash.z > 0.0 && period > 0.0) {
            float phase = mod(g_dash.x + along, period);
            float sd = phase < g_dash.y ? -min(phase, g_dash.y - phase)
                                        : min(phase - g_dash.y, period - phase);
            coverage *= clamp(0.5 - sd, 0.0, 1.0);
        }
        depth_level = floor(coverage * 255.0 + 0.5);
    }
    if (coverage <= 0.0) discard;
#ifdef PHASESPACE_DEPTH
    gl_FragDepth = (u_depth_top - depth_level) / 16777215.0;
#endif
    vec4 c = mix(unpackUnorm4x8(g_colors.x), unpackUnorm4x8(g_colors.y), g_length > 0.0 ? along / g_length : 0.0);
    float a = c.a * coverage;
    o_color = vec4(c.rgb * a, a);
}
#endif

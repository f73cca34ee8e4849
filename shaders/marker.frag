#version 450 core
// Signed distance to the marker's shape; fill coverage and an outline band centred on the
// shape's edge, composited (outline over fill) into one premultiplied fragment.

in vec2 g_local;
flat in vec2 g_half;
flat in vec4 g_fill;
flat in vec4 g_outline;
flat in float g_outline_width;
flat in int g_shape;

layout(location = 0) out vec4 o_color;

float box(vec2 p, vec2 h) {
    vec2 q = abs(p) - h;
    return length(max(q, 0.0)) + min(max(q.x, q.y), 0.0);
}

float shape_distance(vec2 p) {
    if (g_shape == 0) return length(p) - g_half.x;
    if (g_shape == 1) return box(p, g_half);
    if (g_shape == 2) {
        vec2 q = abs(p);
        return (q.x * g_half.y + q.y * g_half.x - g_half.x * g_half.y) / length(g_half);
    }
    float arm = max(0.18 * g_half.x, 0.6);
    vec2 q = p;
    vec2 h = g_half;
    if (g_shape == 4) {
        q = vec2(p.x + p.y, p.x - p.y) * 0.70710678;
        h = vec2(g_half.x);
    }
    return min(box(q, vec2(h.x, arm)), box(q, vec2(arm, h.y)));
}

void main() {
    float sd = shape_distance(g_local);
    float fill = clamp(0.5 - sd, 0.0, 1.0) * g_fill.a;
    float w = 0.5 * g_outline_width;
    float ad = abs(sd);
    float line = max(0.0, min(ad + 0.5, w) - max(ad - 0.5, -w)) * g_outline.a;
    vec4 c = vec4(g_outline.rgb * line, line) + (1.0 - line) * vec4(g_fill.rgb * fill, fill);
    if (c.a <= 0.0) discard;
    o_color = c;
}

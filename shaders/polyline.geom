#version 450 core
// Expands each segment of a line strip with adjacency into a quad around its capsule (the
// segment swept by a disc of the half width, plus an antialiasing margin), in the segment's
// own frame. At a gentle joint (turn under 90 degrees, neighbours long enough) both quads end
// on the joint's bisector, computed identically for both, so every pixel there is shaded
// exactly once by the segment nearest to it: no double blending at joints. At a cap, a sharp
// turn or a very short neighbour the quad reaches the full radius past the end (round join).
// PHASESPACE_SOLID: the variant for solid lines with round caps, which passes the fragment
// shader only what it reads (fewer varyings: less set-up and interpolation per triangle).
layout(lines_adjacency) in;
layout(triangle_strip, max_vertices = 4) out;

in Vertex {
    vec2 pos;
    vec4 color;
    float arc;
    vec4 style;
}
v_in[];

uniform vec2 u_viewport;  // output size, px
uniform float u_margin;   // antialiasing margin around the capsule, px

#ifdef PHASESPACE_SOLID
out vec4 g_local;          // along the segment from its start, across it (px); segment
                           // length, half line width (the same at every corner)
flat out uvec2 g_colors;   // colours at the start and the end, packed RGBA8
#else
out vec2 g_local;          // (along the segment from its start, across it), px
flat out vec4 g_segment;   // segment length, half line width, arc length at the start, dash
flat out float g_gap;      // dash gap
flat out uvec2 g_colors;   // colours at the start and the end, packed RGBA8
flat out vec2 g_caps;      // how far a butt / square cap ends past the start, the end (px);
                           // negative: a round cap or a join
#endif

vec4 to_clip(vec2 p) {
    return vec4(2.0 * p.x / u_viewport.x - 1.0, 1.0 - 2.0 * p.y / u_viewport.y, 0.0, 1.0);
}

void corner(vec2 p, vec2 origin, vec2 t, vec2 n, float len, vec2 caps) {
#ifdef PHASESPACE_SOLID
    g_local = vec4(dot(p - origin, t), dot(p - origin, n), len, v_in[1].style.x);
#else
    g_caps = caps;
    g_local = vec2(dot(p - origin, t), dot(p - origin, n));
    g_segment = vec4(len, v_in[1].style.x, v_in[1].arc, v_in[1].style.y);
    g_gap = v_in[1].style.z;
#endif
    g_colors = uvec2(packUnorm4x8(v_in[1].color), packUnorm4x8(v_in[2].color));
    gl_Position = to_clip(p);
    EmitVertex();
}

// The two corners (at +n side, at -n side) where quads meet at the joint b between
// prev -> b -> next, on the bisector; false if the joint needs round-join overlap instead.
// Written so that both segments at a joint evaluate it on the same three points.
bool miter(vec2 prev, vec2 b, vec2 next, float r, out vec2 plus_n, out vec2 minus_n) {
    vec2 d0 = b - prev, d1 = next - b;
    float l0 = length(d0), l1 = length(d1);
    if (l0 <= 0.0 || l1 <= 0.0) return false;
    vec2 t0 = d0 / l0, t1 = d1 / l1;
    float c = dot(t0, t1);
    if (c <= 0.0) return false;
    vec2 m = vec2(-t0.y, t0.x) + vec2(-t1.y, t1.x);
    float ml = length(m);
    vec2 mu = m / ml;
    // r * tan(turn / 2): how far the bisector cuts into each neighbour's inner side.
    float cut = r * abs(t0.x * t1.y - t0.y * t1.x) / (1.0 + c);
    if (cut > 0.5 * min(l0, l1)) return false;
    float reach = r / dot(mu, vec2(-t0.y, t0.x));
    plus_n = b + mu * reach;
    minus_n = b - mu * reach;
    return true;
}

void main() {
    vec2 a = v_in[1].pos;
    vec2 b = v_in[2].pos;
    vec2 d = b - a;
    float len = length(d);
    vec2 t = len > 0.0 ? d / len : vec2(1.0, 0.0);
    vec2 n = vec2(-t.y, t.x);
    float r = v_in[1].style.x + u_margin;
    // A butt cap ends at the end point, a square one half a width past it (plus the margin
    // for antialiasing); round caps and joins reach the full radius.
    int cap = int(v_in[1].style.w + 0.5);
    float cap_end = cap == 1 ? 0.0 : (cap == 2 ? v_in[1].style.x : -1.0);
    bool start_cap = v_in[0].pos == a, end_cap = v_in[3].pos == b;
    vec2 caps = vec2(start_cap ? cap_end : -1.0, end_cap ? cap_end : -1.0);
    float back = caps.x >= 0.0 ? caps.x + u_margin : r;
    float ahead = caps.y >= 0.0 ? caps.y + u_margin : r;
    vec2 s0p, s0m, e0p, e0m;
    if (!miter(v_in[0].pos, a, b, r, s0p, s0m)) {
        s0p = a - t * back + n * r;
        s0m = a - t * back - n * r;
    }
    if (!miter(a, b, v_in[3].pos, r, e0p, e0m)) {
        e0p = b + t * ahead + n * r;
        e0m = b + t * ahead - n * r;
    }
    corner(s0m, a, t, n, len, caps);
    corner(s0p, a, t, n, len, caps);
    corner(e0m, a, t, n, len, caps);
    corner(e0p, a, t, n, len, caps);
    EndPrimitive();
}

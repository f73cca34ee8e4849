#version 450 core
// An image's texel under the pixel centre (nearest filtering), straight alpha in, premultiplied
// out; transparent texels leave the pixel as it is.

in vec2 v_uv;

uniform sampler2D u_image;

layout(location = 0) out vec4 o_color;

void main() {
    vec4 c = texture(u_image, v_uv);
    if (c.a <= 0.0) discard;
    o_color = vec4(c.rgb * c.a, c.a);
}

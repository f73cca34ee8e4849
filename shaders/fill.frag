#version 450 core
// One premultiplied colour (the stencil decides where).

uniform vec4 u_color;

layout(location = 0) out vec4 o_color;

void main() { o_color = u_color; }

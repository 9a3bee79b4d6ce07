#version 460
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
// Xray of an intermediate image (shadow map, SSAO ...): its red channel as grey.

layout(set = 0, binding = 0) uniform sampler2D image_tex;
layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 o_color;

void main() {
    o_color = vec4(vec3(clamp(texture(image_tex, v_uv).r, 0.0, 1.0)), 1.0);
}

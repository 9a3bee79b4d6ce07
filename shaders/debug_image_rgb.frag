#version 460
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
// Xray of an intermediate HDR colour image (bloom bright pass / blur): Reinhard-compressed rgb.

layout(set = 0, binding = 0) uniform sampler2D image_tex;
layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 o_color;

void main() {
    vec3 c = max(finite_or_zero(texture(image_tex, v_uv).rgb), vec3(0.0));
    o_color = vec4(c / (1.0 + c), 1.0);
}

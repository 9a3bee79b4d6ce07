#version 460
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
// Split-screen xray (the original's): the final image left of the split, the xray channel
// right of it. Pixel centres are compared, so column x shows the final image when
// x + 0.5 < split * width.

layout(set = 0, binding = 0) uniform sampler2D final_tex;
layout(set = 0, binding = 1) uniform sampler2D channel_tex;
layout(push_constant) uniform PushBlock { DebugPush p; } push;
layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 o_color;

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    float split = push.p.params.x * float(textureSize(final_tex, 0).x);
    o_color = gl_FragCoord.x < split ? texelFetch(final_tex, p, 0) : texelFetch(channel_tex, p, 0);
}

#version 460
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
// One direction of the separable 9-tap gaussian of the bloom (ping-pong between two images).

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D src_tex;
layout(set = 0, binding = 1, rgba16f) uniform writeonly image2D blur_out;
layout(push_constant) uniform PushBlock { BloomPush p; } push;

const float W[5] = float[5](0.2270270, 0.1945946, 0.1216216, 0.0540540, 0.0162162);

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(blur_out);
    if (p.x >= size.x || p.y >= size.y) return;
    ivec2 d = ivec2(push.p.params.xy);
    vec3 s = texelFetch(src_tex, p, 0).rgb * W[0];
    for (int i = 1; i < 5; ++i) {
        s += texelFetch(src_tex, clamp(p + d * i, ivec2(0), size - 1), 0).rgb * W[i];
        s += texelFetch(src_tex, clamp(p - d * i, ivec2(0), size - 1), 0).rgb * W[i];
    }
    imageStore(blur_out, p, vec4(min(finite_or_zero(s), vec3(push.p.params.z)), 1.0));
}

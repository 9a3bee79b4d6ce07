#version 460
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
// Auto exposure, pass 2 (one workgroup): log-average luminance from the tiles, target exposure
// key / average clamped to [min, max], adapted from last frame's value in log space.
// State texel: x exposure, y average luminance, z target exposure.

layout(local_size_x = 256) in;
layout(set = 0, binding = 0) uniform sampler2D partial_tex;
layout(set = 0, binding = 1, rgba32f) uniform image2D state;
layout(push_constant) uniform PushBlock { ExposurePush p; } push;

shared float s_sum[256];
shared float s_count[256];

void main() {
    uint i = gl_LocalInvocationIndex;
    ivec2 size = ivec2(push.p.flags.yz);
    float sum = 0.0;
    float count = 0.0;
    for (int t = int(i); t < size.x * size.y; t += 256) {
        vec4 v = texelFetch(partial_tex, ivec2(t % size.x, t / size.x), 0);
        sum += v.x;
        count += v.y;
    }
    s_sum[i] = sum;
    s_count[i] = count;
    barrier();
    for (uint stride = 128u; stride > 0u; stride >>= 1u) {
        if (i < stride) {
            s_sum[i] += s_sum[i + stride];
            s_count[i] += s_count[i + stride];
        }
        barrier();
    }
    if (i != 0u) return;
    float lo = push.p.params.y;
    float hi = push.p.params.z;
    float avg = s_count[0] > 0.0 ? exp(s_sum[0] / s_count[0]) : push.p.params.x;
    float target = clamp(push.p.params.x / max(avg, 1e-4), lo, hi);
    float prev = imageLoad(state, ivec2(0)).x;
    bool reset = push.p.flags.x == 1u || isnan(prev) || isinf(prev) || prev <= 0.0;
    float e = reset ? target : exp(mix(log(prev), log(target), clamp(push.p.params.w, 0.0, 1.0)));
    imageStore(state, ivec2(0), vec4(clamp(e, lo, hi), avg, target, 1.0));
}

#version 460
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
// Shadow-map preview, pass 1 (one workgroup per atlas cell): the nearest and farthest depth
// drawn in the cell (texels below the clear value 1), sampled on a 64x64 grid of it, so that
// pass 2 can stretch each cell's depths over the grey range.

layout(local_size_x = 16, local_size_y = 16) in;
layout(set = 0, binding = 0) uniform sampler2D atlas;
layout(set = 0, binding = 1, rg32f) uniform writeonly image2D ranges;
layout(push_constant) uniform PushBlock { ShadowPreviewPush p; } push;

shared float s_lo[256];
shared float s_hi[256];

void main() {
    uint cell = gl_WorkGroupID.x;
    uint side = push.p.counts.y;
    uint i = gl_LocalInvocationIndex;
    float lo = 1.0;
    float hi = 0.0;
    for (uint y = 0u; y < 4u; y++) {
        for (uint x = 0u; x < 4u; x++) {
            uvec2 g = gl_LocalInvocationID.xy * 4u + uvec2(x, y);
            ivec2 t = ivec2(cell * side + (g.x * 2u + 1u) * side / 128u, (g.y * 2u + 1u) * side / 128u);
            float d = texelFetch(atlas, t, 0).r;
            if (d < 1.0) {
                lo = min(lo, d);
                hi = max(hi, d);
            }
        }
    }
    s_lo[i] = lo;
    s_hi[i] = hi;
    barrier();
    for (uint stride = 128u; stride > 0u; stride >>= 1u) {
        if (i < stride) {
            s_lo[i] = min(s_lo[i], s_lo[i + stride]);
            s_hi[i] = max(s_hi[i], s_hi[i + stride]);
        }
        barrier();
    }
    if (i == 0u) {
        imageStore(ranges, ivec2(cell, 0), vec4(s_lo[0], s_hi[0], 0.0, 0.0));
    }
}

#version 460
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
// Auto exposure, pass 1: per 64x64 tile of the HDR image (16x16 threads, 4x4 texels each), the sum of log luminance and the
// number of texels (non-finite texels are skipped, luminance is clamped to [1e-4, 65504]).

layout(local_size_x = 16, local_size_y = 16) in;
layout(set = 0, binding = 0) uniform sampler2D hdr;
layout(set = 0, binding = 1, rgba32f) uniform writeonly image2D partial_out;

shared float s_sum[256];
shared float s_count[256];

void main() {
    // Each thread sums a 4x4 block: a workgroup covers a 64x64 tile.
    ivec2 base = ivec2(gl_GlobalInvocationID.xy) * 4;
    ivec2 size = textureSize(hdr, 0);
    uint i = gl_LocalInvocationIndex;
    float sum = 0.0;
    float count = 0.0;
    for (int y = 0; y < 4; ++y) {
        for (int x = 0; x < 4; ++x) {
            ivec2 p = base + ivec2(x, y);
            if (p.x >= size.x || p.y >= size.y) continue;
            vec3 c = texelFetch(hdr, p, 0).rgb;
            if (any(isnan(c)) || any(isinf(c))) continue;
            sum += log(clamp(luminance(max(c, vec3(0.0))), 1e-4, 65504.0));
            count += 1.0;
        }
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
    if (i == 0u) imageStore(partial_out, ivec2(gl_WorkGroupID.xy), vec4(s_sum[0], s_count[0], 0.0, 1.0));
}

#version 460
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
// Box blur of the raw SSAO over (2r+1)^2 texels (the original's "blur size").

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform SsaoBlock { SsaoConstants s; } ssao;
layout(set = 0, binding = 1) uniform sampler2D ao_raw;
layout(set = 0, binding = 2, r32f) uniform writeonly image2D ao_out;

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(ao_out);
    if (p.x >= size.x || p.y >= size.y) return;
    int r = int(ssao.s.blur.x);
    float sum = 0.0;
    float n = 0.0;
    for (int y = -r; y <= r; ++y) {
        for (int x = -r; x <= r; ++x) {
            sum += texelFetch(ao_raw, clamp(p + ivec2(x, y), ivec2(0), size - 1), 0).r;
            n += 1.0;
        }
    }
    imageStore(ao_out, p, vec4(sum / n));
}

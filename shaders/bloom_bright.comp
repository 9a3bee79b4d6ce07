#version 460
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
// Bloom bright pass: downsamples the HDR image by `factor` (box over factor^2 texels) keeping
// what exceeds the threshold on colour-weighted luminance. Every texel is sanitised first:
// NaN/Inf -> 0 and clamped to a finite max, so no later sum can overflow fp16 (65504).

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D hdr;
layout(set = 0, binding = 1, rgba16f) uniform writeonly image2D bright_out;
layout(push_constant) uniform PushBlock { BloomPush p; } push;

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(bright_out);
    if (p.x >= size.x || p.y >= size.y) return;
    int f = int(push.p.params.z);
    ivec2 src = textureSize(hdr, 0) - 1;
    float threshold = push.p.params.x;
    float max_value = push.p.params.y;
    vec3 sum = vec3(0.0);
    for (int y = 0; y < f; ++y) {
        for (int x = 0; x < f; ++x) {
            vec3 c = texelFetch(hdr, min(p * f + ivec2(x, y), src), 0).rgb;
            c = clamp(finite_or_zero(c), vec3(0.0), vec3(max_value));
            float l = dot(c, push.p.weights.rgb);
            // Keep the part above the threshold (no hard edge at the threshold).
            sum += c * (max(l - threshold, 0.0) / max(l, 1e-4));
        }
    }
    imageStore(bright_out, p, vec4(sum / float(f * f), 1.0));
}

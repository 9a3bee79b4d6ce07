#version 460
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "brdf.glsl"
#include "ibl.glsl"
// The split-sum BRDF LUT (Karis 2013): texel (x, y) at n.v = (x + 0.5) / w, roughness =
// (y + 0.5) / h holds (A, B) with the specular directional albedo = F0 * A + B, integrated by
// GGX importance sampling with the same height-correlated Smith visibility as the direct light
// (brdf.glsl). Generated once into a persistent image. push.p.params.x: sample count.

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, rgba16f) uniform writeonly image2D lut_out;
layout(push_constant) uniform PushBlock { IblPush p; } push;

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(lut_out);
    if (p.x >= size.x || p.y >= size.y) return;
    float ndv = (float(p.x) + 0.5) / float(size.x);
    float roughness = max((float(p.y) + 0.5) / float(size.y), PBR_MIN_ROUGHNESS);
    float a = roughness * roughness;
    float a2 = a * a;
    vec3 v = vec3(sqrt(1.0 - ndv * ndv), 0.0, ndv);
    uint count = uint(push.p.params.x);
    vec2 ab = vec2(0.0);
    for (uint i = 0u; i < count; ++i) {
        vec3 h = ggx_half_vector(hammersley(i, count), a);
        vec3 l = 2.0 * dot(v, h) * h - v;
        float ndl = l.z;
        if (ndl <= 0.0) continue;
        float ndh = max(h.z, 0.0);
        float vdh = max(dot(v, h), 0.0);
        // BRDF * n.l / pdf with pdf = D n.h / (4 v.h): V * 4 n.l v.h / n.h (D and F cancel).
        float g = v_smith_ggx_correlated(ndv, ndl, a2) * 4.0 * ndl * vdh / max(ndh, 1e-6);
        float fc = pow(1.0 - vdh, 5.0);
        ab += vec2(1.0 - fc, fc) * g;
    }
    imageStore(lut_out, p, vec4(ab / float(count), 0.0, 1.0));
}

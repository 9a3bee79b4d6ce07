#version 460
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "ibl.glsl"
// One roughness mip of the prefiltered specular environment (Karis 2013, split sum, n = v = r):
// GGX importance samples of the captured cube, weighted by n.l, each read at the source mip
// whose texel solid angle matches the sample's PDF footprint (filtered importance sampling,
// Colbert & Krivanek 2007, GPU Gems 3 ch. 20) so few samples give no fireflies.
// push.p.params: x roughness, y sample count, z source mip-0 side, w source mip count.

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2DArray env_tex;
layout(set = 0, binding = 1, rgba16f) uniform writeonly image2DArray spec_out;
layout(push_constant) uniform PushBlock { IblPush p; } push;

void main() {
    ivec3 p = ivec3(gl_GlobalInvocationID);
    ivec2 size = imageSize(spec_out).xy;
    if (p.x >= size.x || p.y >= size.y || p.z >= 6) return;
    vec3 n = cube_dir(uint(p.z), (vec2(p.xy) + 0.5) / vec2(size));
    float roughness = push.p.params.x;
    if (roughness <= 0.0) {
        // A mirror: the capture itself.
        imageStore(spec_out, p, vec4(textureLod(env_tex, cube_coord(n), 0.0).rgb, 1.0));
        return;
    }
    float a = roughness * roughness;
    float a2 = a * a;
    uint count = uint(push.p.params.y);
    float side = push.p.params.z;
    float max_lod = push.p.params.w - 1.0;
    // Solid angle of one texel of the source's mip 0.
    float texel_sa = 4.0 * PI / (6.0 * side * side);
    vec3 t, b;
    basis_of(n, t, b);
    vec3 sum = vec3(0.0);
    float weight = 0.0;
    for (uint i = 0u; i < count; ++i) {
        vec3 hl = ggx_half_vector(hammersley(i, count), a);
        vec3 h = t * hl.x + b * hl.y + n * hl.z;
        vec3 l = 2.0 * dot(n, h) * h - n;
        float ndl = dot(n, l);
        if (ndl <= 0.0) continue;
        // pdf of l = D(h) (n.h) / (4 v.h), with v = n: D / 4.
        float ndh = max(hl.z, 0.0);
        float d = ndh * ndh * (a2 - 1.0) + 1.0;
        float D = a2 / (PI * d * d);
        float sample_sa = 1.0 / (float(count) * max(D * 0.25, 1e-8));
        float lod = clamp(0.5 * log2(sample_sa / texel_sa) + 1.0, 0.0, max_lod);
        sum += textureLod(env_tex, cube_coord(l), lod).rgb * ndl;
        weight += ndl;
    }
    imageStore(spec_out, p, vec4(sum / max(weight, 1e-6), 1.0));
}

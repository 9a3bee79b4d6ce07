#version 460
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "ibl.glsl"
// Diffuse irradiance as 9 SH coefficients of the environment's radiance (Ramamoorthi &
// Hanrahan 2001): one workgroup projects every texel of one mip of the captured cube, each
// weighted by its exact solid angle, and reduces in shared memory. Texel i of `sh_out` (9x1)
// holds L_i (rgb); the lighting pass applies the cosine-lobe band factors.
// push.p.params: x the mip read, y its side in texels.

layout(local_size_x = 64) in;
layout(set = 0, binding = 0) uniform sampler2DArray env_tex;
layout(set = 0, binding = 1, rgba32f) uniform writeonly image2D sh_out;
layout(push_constant) uniform PushBlock { IblPush p; } push;

shared vec3 partial[64][9];

void main() {
    uint tid = gl_LocalInvocationID.x;
    int lod = int(push.p.params.x);
    int side = int(push.p.params.y);
    vec3 acc[9];
    for (int k = 0; k < 9; ++k) acc[k] = vec3(0.0);
    int total = 6 * side * side;
    for (int i = int(tid); i < total; i += 64) {
        int face = i / (side * side);
        int r = i - face * side * side;
        ivec2 xy = ivec2(r % side, r / side);
        vec3 d = cube_dir(uint(face), (vec2(xy) + 0.5) / float(side));
        float w = cube_texel_solid_angle(vec2(xy), float(side));
        vec3 c = texelFetch(env_tex, ivec3(xy, face), lod).rgb * w;
        float b[9];
        sh9_basis(d, b);
        for (int k = 0; k < 9; ++k) acc[k] += c * b[k];
    }
    for (int k = 0; k < 9; ++k) partial[tid][k] = acc[k];
    barrier();
    for (uint s = 32u; s > 0u; s >>= 1u) {
        if (tid < s) {
            for (int k = 0; k < 9; ++k) partial[tid][k] += partial[tid + s][k];
        }
        barrier();
    }
    if (tid < 9u) imageStore(sh_out, ivec2(tid, 0), vec4(partial[0][tid], 1.0));
}

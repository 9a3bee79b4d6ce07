#version 460
#extension GL_GOOGLE_include_directive : require
// Coarse occupancy: the maximum over each 4^3 group of bricks (one texel per 32^3 voxels), for
// the coarse cells lo.xyz .. hi.xyz (exclusive).
#include "common.glsl"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(set = 0, binding = 0, r32f) uniform readonly image3D bricks_in;
layout(set = 0, binding = 1, r32f) uniform writeonly image3D coarse_out;
layout(push_constant) uniform VolumeBuildPushBlock { VolumeBuildPush v; } push;

void main() {
    ivec3 c = push.v.lo.xyz + ivec3(gl_GlobalInvocationID);
    if (any(greaterThanEqual(c, min(push.v.hi.xyz, imageSize(coarse_out))))) return;
    ivec3 n = imageSize(bricks_in);
    ivec3 hi = min(c * 4 + 4, n);
    float m = 0.0;
    for (int z = c.z * 4; z < hi.z; ++z)
        for (int y = c.y * 4; y < hi.y; ++y)
            for (int x = c.x * 4; x < hi.x; ++x) m = max(m, imageLoad(bricks_in, ivec3(x, y, z)).r);
    imageStore(coarse_out, c, vec4(m));
}

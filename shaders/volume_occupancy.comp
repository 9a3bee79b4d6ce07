#version 460
#extension GL_GOOGLE_include_directive : require
// Brick occupancy of a voxel volume: the maximum occupancy value (alpha, or the scalar) over
// each 8^3 brick, dilated by one voxel on every side so trilinear samples near a brick's faces
// are covered. The ray march skips bricks below its threshold. One dispatch rebuilds the bricks
// lo.xyz .. hi.xyz (exclusive; the whole volume, or part of it). With OCCUPANCY_ADD in hi.w
// only the voxels of the chunk local.xyz .. local.xyz + params.w count, combined with the
// brick's value (voxels were added there, nothing else changed: the bricks around a streamed
// chunk that arrived in an empty region).
#include "common.glsl"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(set = 0, binding = 0) uniform sampler3D src_volume;
layout(set = 0, binding = 1, r32f) uniform image3D bricks_out;
layout(push_constant) uniform VolumeBuildPushBlock { VolumeBuildPush v; } push;

void main() {
    ivec3 b = push.v.lo.xyz + ivec3(gl_GlobalInvocationID);
    if (any(greaterThanEqual(b, min(push.v.hi.xyz, imageSize(bricks_out))))) return;
    ivec3 dims = ivec3(push.v.dims.xyz);
    bool scalar = (push.v.dims.w & VOLUME_SCALAR) != 0u;
    ivec3 lo = max(b * 8 - 1, ivec3(0));
    ivec3 hi = min(b * 8 + 9, dims);
    bool add = (uint(push.v.hi.w) & 8u) != 0u;
    if (add) {
        lo = max(lo, ivec3(push.v.local.xyz));
        hi = min(hi, ivec3(push.v.local.xyz) + int(push.v.params.w));
    }
    float m = add ? imageLoad(bricks_out, b).r : 0.0;
    for (int z = lo.z; z < hi.z; ++z)
        for (int y = lo.y; y < hi.y; ++y)
            for (int x = lo.x; x < hi.x; ++x) {
                vec4 t = texelFetch(src_volume, ivec3(x, y, z), 0);
                m = max(m, scalar ? t.r : t.a);
            }
    imageStore(bricks_out, b, vec4(m));
}

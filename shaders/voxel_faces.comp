#version 460
#extension GL_GOOGLE_include_directive : require
// Visible faces of a voxel volume: each solid voxel gets 6 flags (bit f set when the neighbour
// across face f is empty or outside; f = 0 -x, 1 +x, 2 -y, 3 +y, 4 -z, 5 +z); voxels with any
// visible face are appended (position packed 10:10:10, flags) and counted in the vertex count of
// the indirect draw of voxel_raster.
#include "common.glsl"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(set = 0, binding = 0) uniform sampler3D src_volume;
layout(set = 0, binding = 1, std430) writeonly buffer FaceBlock { uvec2 f[]; } faces;
layout(set = 0, binding = 2, std430) buffer IndirectBlock { uint vertex_count; uint instance_count; uint first_vertex; uint first_instance; } draw;
layout(push_constant) uniform VolumePushBlock { VolumePush v; } push;

bool solid(ivec3 p, ivec3 dims, bool scalar, float thr) {
    if (any(lessThan(p, ivec3(0))) || any(greaterThanEqual(p, dims))) return false;
    vec4 t = texelFetch(src_volume, p, 0);
    return (scalar ? t.r : t.a) >= thr;
}

void main() {
    ivec3 p = ivec3(gl_GlobalInvocationID);
    ivec3 dims = ivec3(push.v.dims.xyz);
    if (any(greaterThanEqual(p, dims))) return;
    bool scalar = (push.v.dims.w & VOLUME_SCALAR) != 0u;
    float thr = scalar ? push.v.params.x : 0.5 / 255.0;
    if (!solid(p, dims, scalar, thr)) return;
    const ivec3 offs[6] = ivec3[6](ivec3(-1, 0, 0), ivec3(1, 0, 0), ivec3(0, -1, 0), ivec3(0, 1, 0), ivec3(0, 0, -1), ivec3(0, 0, 1));
    uint mask = 0u;
    for (int f = 0; f < 6; ++f) {
        if (!solid(p + offs[f], dims, scalar, thr)) mask |= 1u << f;
    }
    if (mask == 0u) return;
    uint i = atomicAdd(draw.vertex_count, 1u);
    if (i < uint(push.v.params.z)) faces.f[i] = uvec2(uint(p.x) | (uint(p.y) << 10) | (uint(p.z) << 20), mask);
}

#version 460
#extension GL_GOOGLE_include_directive : require
// GPU culling of the meshed terrain: one invocation per chunk slot writes the slot's six
// VkDrawIndirectCommands (one per face direction): instanceCount 0 when the chunk is empty,
// outside the view frustum (p-vertex test of its AABB, eye-relative terrain voxels) or, with
// params.y = 1, when the face direction points away from the eye for every voxel of the chunk
// (+a faces are invisible when the eye's a < the chunk's min a, -a faces when it is > max a);
// with params.y = 2, when it points along the light's direction of travel (planes[4].xyz).
// firstVertex = 6 x the face range's first quad (terrain_draw.vert pulls the quad), and
// firstInstance = the slot (the chunk table entry the vertex shader reads). Chunks of LOD level
// L (counts[7]) are 2^L times the chunk side.
#include "common.glsl"

layout(local_size_x = 64) in;
layout(set = 0, binding = 0, std430) readonly buffer ChunkBlock { TerrainChunkGpu c[]; } chunks;
layout(set = 0, binding = 1, std430) writeonly buffer DrawBlock { uint d[]; } draws;
layout(push_constant) uniform TerrainCullBlock { TerrainCullPush p; } push;

void main() {
    uint s = gl_GlobalInvocationID.x;
    if (s >= push.p.params.x) return;
    TerrainChunkGpu c = chunks.c[s];
    vec3 lo = vec3(c.min.xyz - push.p.eye.xyz) - push.p.frac.xyz;
    // a chunk of LOD level counts[7] is 2^level chunk sides wide
    vec3 hi = lo + vec3(push.p.frac.w * float(1u << c.counts[7]));
    bool visible = c.min.w != 0;
    // params.y = 2 (the sun's shadow map): planes[4] is not a plane but the light's direction
    // of travel (terrain axes); faces whose normal points along it are skipped.
    bool light = push.p.params.y == 2u;
    for (int i = 0; i < (light ? 4 : 5); ++i) {
        vec4 pl = push.p.planes[i];
        vec3 pv = vec3(pl.x >= 0.0 ? hi.x : lo.x, pl.y >= 0.0 ? hi.y : lo.y, pl.z >= 0.0 ? hi.z : lo.z);
        // Written as the CPU reference (terrain_mesh::cull_chunk) writes it, no fma.
        float dist = pl.x * pv.x;
        dist = dist + pl.y * pv.y;
        dist = dist + pl.z * pv.z;
        dist = dist + pl.w;
        if (dist < 0.0) visible = false;
    }
    uint first = c.counts[0];
    for (int f = 0; f < 6; ++f) {
        int a = f / 2;
        bool toward = light ? ((f & 1) == 1 ? push.p.planes[4][a] <= 0.0 : push.p.planes[4][a] >= 0.0) : ((f & 1) == 1 ? lo[a] < 0.0 : hi[a] > 0.0);
        bool draw = visible && c.counts[1 + f] > 0u && (push.p.params.y == 0u || toward);
        uint o = (s * 6u + uint(f)) * 4u;
        draws.d[o + 0u] = c.counts[1 + f] * 6u;
        draws.d[o + 1u] = draw ? 1u : 0u;
        draws.d[o + 2u] = first * 6u;
        draws.d[o + 3u] = s;
        first += c.counts[1 + f];
    }
}

#version 460
#extension GL_GOOGLE_include_directive : require
// Vertex pulling of the meshed terrain's packed quads (8 bytes, src/voxel/mesh/packed.rs): no
// vertex buffers; quad = gl_VertexIndex / 6 (firstVertex = 6 x the chunk's face range), corner
// = gl_VertexIndex % 6 (two triangles, CCW from outside, diagonal flipped towards the brighter
// AO pair as quads_to_mesh does), chunk = gl_InstanceIndex (firstInstance = its table slot).
// Terrain voxel point (x, y, z) (z up) is world (x, z, -y) x voxel size, relative to the eye.
#include "common.glsl"

layout(set = 0, binding = 0) uniform FrameBlock { FrameConstants f; } frame;
layout(set = 0, binding = 1, std430) readonly buffer QuadBlock { uvec2 q[]; } quads;
layout(set = 0, binding = 2, std430) readonly buffer ChunkBlock { TerrainChunkGpu c[]; } chunks;
layout(set = 0, binding = 3, std430) readonly buffer PaletteBlock { uint k[]; } palette;
layout(push_constant) uniform TerrainDrawBlock { TerrainDrawPush p; } push;

layout(location = 0) flat out vec3 v_normal;
layout(location = 1) flat out vec3 v_albedo;
layout(location = 2) out float v_ao;

vec3 srgb_decode(vec3 c) {
    return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), greaterThan(c, vec3(0.04045)));
}

void main() {
    uint qi = uint(gl_VertexIndex) / 6u;
    uint corner = uint(gl_VertexIndex) % 6u;
    uvec2 q = quads.q[qi];
    ivec3 mn = ivec3(q.x & 63u, (q.x >> 6) & 63u, (q.x >> 12) & 63u);
    int w = int((q.x >> 18) & 63u) + 1;
    int h = int((q.x >> 24) & 63u) + 1;
    uint face = q.y & 7u;
    uint ao = (q.y >> 3) & 255u;
    int a = int(face / 2u);
    bool positive = (face & 1u) == 1u;
    // Corners (du, dv) in winding order: CCW seen from outside the face.
    ivec2 pc[4] = ivec2[4](ivec2(0, 0), ivec2(1, 0), ivec2(1, 1), ivec2(0, 1));
    ivec2 nc[4] = ivec2[4](ivec2(0, 0), ivec2(0, 1), ivec2(1, 1), ivec2(1, 0));
    uint lv[4];
    for (int k = 0; k < 4; ++k) {
        ivec2 d = positive ? pc[k] : nc[k];
        lv[k] = (ao >> (2 * (d.x + 2 * d.y))) & 3u;
    }
    uint tri_a[6] = uint[6](0u, 1u, 2u, 0u, 2u, 3u);
    uint tri_b[6] = uint[6](1u, 2u, 3u, 1u, 3u, 0u);
    uint k = lv[0] + lv[2] >= lv[1] + lv[3] ? tri_a[corner] : tri_b[corner];
    ivec2 d = positive ? pc[k] : nc[k];
    ivec3 p = mn;
    if (positive) p[a] += 1;
    p[(a + 1) % 3] += d.x * w;
    p[(a + 2) % 3] += d.y * h;
    TerrainChunkGpu c = chunks.c[gl_InstanceIndex];
    vec3 t = vec3(c.min.xyz + p - push.p.eye.xyz) - push.p.frac.xyz;
    vec3 world = vec3(t.x, t.z, -t.y) * push.p.frac.w;
    gl_Position = frame.f.view_proj * vec4(world, 1.0);
    vec3 n = vec3(0.0);
    n[a] = positive ? 1.0 : -1.0;
    v_normal = vec3(n.x, n.z, -n.y);
    v_albedo = srgb_decode(unpackUnorm4x8(palette.k[q.y >> 16]).rgb);
    v_ao = float(lv[k]) / 3.0;
}

// Vertex pulling of the meshed terrain's packed quads (8 bytes, src/voxel/mesh/packed.rs),
// shared by terrain_draw.vert and terrain_shadow.vert; the including shader declares `quads`
// (uvec2 per quad) and `chunks` (TerrainChunkGpu per slot). Quad = vertex / 6, corner =
// vertex % 6 (two triangles, CCW from outside, diagonal flipped towards the brighter AO pair as
// quads_to_mesh does), chunk = the draw's firstInstance (its table slot). Terrain voxel point
// (x, y, z) (z up) is world (x, z, -y) x voxel size, relative to `eye` + `frac` (terrain voxels).
#ifndef TERRAIN_QUAD_GLSL
#define TERRAIN_QUAD_GLSL

struct TerrainVertex {
    vec3 rel;     // world position relative to the eye
    vec3 normal;  // world normal
    uint colour;  // palette index
    float ao;     // 0..1
    uint level;   // the chunk's LOD level
};

TerrainVertex terrain_vertex(uint vertex_index, uint slot, ivec3 eye, vec3 frac, float voxel_size) {
    uint qi = vertex_index / 6u;
    uint corner = vertex_index % 6u;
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
    TerrainChunkGpu c = chunks.c[slot];
    // cells of a chunk of LOD level L (counts[7]) are 2^L voxels
    vec3 t = vec3(c.min.xyz + (p << c.counts[7]) - eye) - frac;
    vec3 n = vec3(0.0);
    n[a] = positive ? 1.0 : -1.0;
    TerrainVertex v;
    v.rel = vec3(t.x, t.z, -t.y) * voxel_size;
    v.normal = vec3(n.x, n.z, -n.y);
    v.colour = q.y >> 16;
    v.ao = float(lv[k]) / 3.0;
    v.level = c.counts[7];
    return v;
}
#endif

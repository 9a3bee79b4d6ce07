#version 460
#extension GL_GOOGLE_include_directive : require
// Visible faces of a voxel volume: each solid voxel gets 6 flags (bit f set when the neighbour
// across face f is empty or outside the volume; f = 0 -x, 1 +x, 2 -y, 3 +y, 4 -z, 5 +z); voxels
// with any visible face are appended (position packed 10:10:10, flags) and counted in the
// vertex count of an indirect draw of voxel_raster / voxel_shadow.
//
// One dispatch covers the voxels lo.xyz .. hi.xyz (exclusive) and may split them in two lists:
// a chunk's core (voxels off its outer layer: their flags depend on the chunk alone) and its
// shell (the outer layer: its flags depend on the neighbouring chunks too), the chunk being
// local.xyz .. local.xyz + params.w (params.w 0: no chunk, one list). hi.w selects what is
// emitted (1 core, 2 shell; 4: the chunk's shell voxels by index instead of the box, for
// rebuilding only the shell); lists.x / lists.y are the draw commands counting the core /
// shell faces, lists.z / lists.w the first face of each list, local.w / lo.w the capacity of
// the core / shell list; positions are stored minus local.xyz (the draw's firstInstance adds
// the chunk's corner back). A whole-volume build uses one list (same draw, same first face).
#include "common.glsl"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(set = 0, binding = 0) uniform sampler3D src_volume;
layout(set = 0, binding = 1, std430) writeonly buffer FaceBlock { uvec2 f[]; } faces;
struct DrawCommand { uint vertex_count; uint instance_count; uint first_vertex; uint first_instance; };
layout(set = 0, binding = 2, std430) buffer IndirectBlock { DrawCommand cmd[]; } draw;
layout(push_constant) uniform VolumeBuildPushBlock { VolumeBuildPush v; } push;

bool solid(ivec3 p, ivec3 dims, bool scalar, float thr) {
    if (any(lessThan(p, ivec3(0))) || any(greaterThanEqual(p, dims))) return false;
    vec4 t = texelFetch(src_volume, p, 0);
    return (scalar ? t.r : t.a) >= thr;
}

// Voxel `i` of the outer layer of an n^3 chunk: the two x layers, then the two y layers
// without their x edges, then the two z layers without their x and y edges (disjoint).
ivec3 shell_voxel(int i, int n) {
    int m = n - 2;
    if (i < 2 * n * n) return ivec3((i / (n * n)) * (n - 1), i % n, (i % (n * n)) / n);
    i -= 2 * n * n;
    if (i < 2 * m * n) return ivec3(1 + i % m, (i / (m * n)) * (n - 1), (i % (m * n)) / m);
    i -= 2 * m * n;
    return ivec3(1 + i % m, 1 + (i % (m * m)) / m, (i / (m * m)) * (n - 1));
}

void main() {
    ivec3 dims = ivec3(push.v.dims.xyz);
    uint mode = uint(push.v.hi.w);
    int cs = int(push.v.params.w);
    ivec3 p;
    bool shell;
    if ((mode & 4u) != 0u) {
        ivec3 g = ivec3(gl_GlobalInvocationID);
        int i = g.x + 16 * (g.y + 16 * g.z);
        if (i >= cs * cs * cs - (cs - 2) * (cs - 2) * (cs - 2)) return;
        p = ivec3(push.v.local.xyz) + shell_voxel(i, cs);
        shell = true;
    } else {
        p = push.v.lo.xyz + ivec3(gl_GlobalInvocationID);
        if (any(greaterThanEqual(p, min(push.v.hi.xyz, dims)))) return;
        ivec3 q = p - ivec3(push.v.local.xyz);
        shell = cs > 0 && (any(equal(q, ivec3(0))) || any(equal(q, ivec3(cs - 1))));
        if ((mode & (shell ? 2u : 1u)) == 0u) return;
    }
    bool scalar = (push.v.dims.w & VOLUME_SCALAR) != 0u;
    float thr = scalar ? push.v.params.x : 0.5 / 255.0;
    if (!solid(p, dims, scalar, thr)) return;
    const ivec3 offs[6] = ivec3[6](ivec3(-1, 0, 0), ivec3(1, 0, 0), ivec3(0, -1, 0), ivec3(0, 1, 0), ivec3(0, 0, -1), ivec3(0, 0, 1));
    uint mask = 0u;
    for (int f = 0; f < 6; ++f) {
        if (!solid(p + offs[f], dims, scalar, thr)) mask |= 1u << f;
    }
    if (mask == 0u) return;
    uint list = shell ? push.v.lists.y : push.v.lists.x;
    uint base = shell ? push.v.lists.w : push.v.lists.z;
    uint cap = shell ? uint(push.v.lo.w) : push.v.local.w;
    uint i = atomicAdd(draw.cmd[list].vertex_count, 1u);
    uvec3 q = uvec3(p) - push.v.local.xyz;
    if (i < cap) faces.f[base + i] = uvec2(q.x | (q.y << 10) | (q.z << 20), mask);
}

#version 460
#extension GL_GOOGLE_include_directive : require
// Voxel cubes into the shadow map: every visible face (flags from voxel_faces.comp) of each
// voxel, depth only, positions relative to the shadow map's origin (push origin), into the
// atlas cell whose matrix is pushed (the pass sets that cell's viewport), turned by the
// volume's axes.
#include "common.glsl"
#include "volume_axes.glsl"

layout(points) in;
layout(triangle_strip, max_vertices = 24) out;
layout(push_constant) uniform VoxelShadowPushBlock { VoxelShadowPush v; } push;
layout(location = 0) flat in uvec2 v_voxel[];

void main() {
    uint mask = v_voxel[0].y;
    if (mask == 0u) return;
    uint p = v_voxel[0].x;
    ivec3 v = ivec3(p & 1023u, (p >> 10) & 1023u, (p >> 20) & 1023u);
    vec3 vs = push.v.voxel_size.xyz;
    // In the volume's own axes, turned into the world at the end (push axes).
    uint ka = uint(push.v.axes.w + 0.5);
    mat3 axes = quat_axes(push.v.axes.xyz, ka & 3u, ka >= 4u);
    vec3 centre = (vec3(v) + 0.5) * vs;
    vec3 h = 0.5 * vs;
    for (int f = 0; f < 6; ++f) {
        if ((mask & (1u << f)) == 0u) continue;
        int a = f / 2;
        vec3 n = vec3(0.0);
        n[a] = (f & 1) == 1 ? 1.0 : -1.0;
        vec3 fc = centre + n * h;
        vec3 u = vec3(0.0);
        vec3 w = vec3(0.0);
        u[(a + 1) % 3] = h[(a + 1) % 3];
        w[(a + 2) % 3] = h[(a + 2) % 3];
        vec3 corners[4] = vec3[4](fc - u - w, fc + u - w, fc - u + w, fc + u + w);
        for (int k = 0; k < 4; ++k) {
            gl_Position = push.v.light_view_proj * vec4(push.v.origin.xyz + axes * corners[k], 1.0);
            EmitVertex();
        }
        EndPrimitive();
    }
}

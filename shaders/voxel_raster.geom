#version 460
#extension GL_GOOGLE_include_directive : require
// Expands a voxel into the quads of its visible faces (flags from voxel_faces.comp) that face
// the camera, as a cube of edge cube_scale * voxel_size around the voxel centre, turned by the
// volume's axes.
#include "common.glsl"
#define VOLUME_NO_PAGES
#include "volume.glsl"

layout(points) in;
layout(triangle_strip, max_vertices = 24) out;
layout(set = 0, binding = 0) uniform FrameBlock { FrameConstants f; } frame;
layout(location = 0) flat in uvec2 v_voxel[];
layout(location = 0) flat out vec3 g_normal;
layout(location = 1) flat out vec3 g_albedo;

void main() {
    uint mask = v_voxel[0].y;
    if (mask == 0u) return;
    uint p = v_voxel[0].x;
    ivec3 v = ivec3(p & 1023u, (p >> 10) & 1023u, (p >> 20) & 1023u);
    vec3 vs = push.v.voxel_size.xyz;
    mat3 axes = volume_axes();
    vec3 centre = (vec3(v) + 0.5) * vs;
    vec3 h = 0.5 * push.v.voxel_size.w * vs;
    vec3 albedo = volume_is_scalar() ? scalar_albedo() : texelFetch(volume_tex, v, 0).rgb;
    for (int f = 0; f < 6; ++f) {
        if ((mask & (1u << f)) == 0u) continue;
        int a = f / 2;
        vec3 n = vec3(0.0);
        n[a] = (f & 1) == 1 ? 1.0 : -1.0;
        vec3 fc = centre + n * h;
        // The camera is at the origin: skip faces turned away from it.
        vec3 nw = axes * n;
        if (dot(nw, push.v.origin.xyz + axes * fc) >= 0.0) continue;
        vec3 u = vec3(0.0);
        vec3 w = vec3(0.0);
        u[(a + 1) % 3] = h[(a + 1) % 3];
        w[(a + 2) % 3] = h[(a + 2) % 3];
        vec3 corners[4] = vec3[4](fc - u - w, fc + u - w, fc - u + w, fc + u + w);
        for (int k = 0; k < 4; ++k) {
            g_normal = nw;
            g_albedo = albedo;
            gl_Position = frame.f.view_proj * vec4(push.v.origin.xyz + axes * corners[k], 1.0);
            EmitVertex();
        }
        EndPrimitive();
    }
}

#version 460
// The radiance volume as voxels (render::passes::gi_voxel_view; the `gi_voxels` xray): per
// pixel, the camera ray walks the voxels of mip `push.t.pad.z` exactly (Amanatides and Woo
// 1987, "A Fast Voxel Traversal Algorithm for Ray Tracing") and composites each voxel's
// premultiplied radiance front to back, as a cone of that mip would see it (gi_sample: the
// isotropic mip, or the directional chains facing the ray with anisotropic mips). Black where
// the ray meets nothing; the scene's surfaces are not drawn.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform FrameBlock { FrameConstants f; } frame;
layout(set = 0, binding = 1) uniform sampler3D gi_volume;
#ifdef WITH_GI_ANISO
layout(set = 0, binding = 2) uniform sampler3D gi_aniso_px;
layout(set = 0, binding = 3) uniform sampler3D gi_aniso_nx;
layout(set = 0, binding = 4) uniform sampler3D gi_aniso_py;
layout(set = 0, binding = 5) uniform sampler3D gi_aniso_ny;
layout(set = 0, binding = 6) uniform sampler3D gi_aniso_pz;
layout(set = 0, binding = 7) uniform sampler3D gi_aniso_nz;
#endif
#include "gi.glsl"
layout(set = 0, binding = 8, rgba16f) uniform writeonly image2D hdr_out;
layout(push_constant) uniform PushBlock { GiTrace t; } push;

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(hdr_out);
    if (p.x >= size.x || p.y >= size.y) return;
    vec2 uv = (vec2(p) + 0.5) / vec2(size);
    // Reverse-Z infinite far: w = 0 gives the view direction (camera-relative).
    vec3 dir = normalize((frame.f.inv_view_proj * vec4(uv * 2.0 - 1.0, 0.0, 1.0)).xyz);
    float level = clamp(floor(push.t.pad.z), 0.0, push.t.dims.w - 1.0);
    float cell = push.t.origin.w * exp2(level);
    vec3 dims = max(floor(push.t.dims.xyz / exp2(level)), vec3(1.0));
    // The ray in the mip's voxel units: the eye is at the camera-relative origin.
    vec3 o = -push.t.origin.xyz / cell;
    vec3 d = dir;
    vec3 sgn = vec3(d.x >= 0.0 ? 1.0 : -1.0, d.y >= 0.0 ? 1.0 : -1.0, d.z >= 0.0 ? 1.0 : -1.0);
    vec3 inv = sgn / max(abs(d), vec3(1e-8));
    vec3 t0 = (vec3(0.0) - o) * inv, t1 = (dims - o) * inv;
    float enter = max(max(min(t0.x, t1.x), min(t0.y, t1.y)), max(min(t0.z, t1.z), 0.0));
    float leave = min(min(max(t0.x, t1.x), max(t0.y, t1.y)), max(t0.z, t1.z));
    vec3 c = vec3(0.0);
    float a = 0.0;
    if (enter < leave) {
        vec3 start = o + d * (enter + 1e-4);
        ivec3 v = clamp(ivec3(floor(start)), ivec3(0), ivec3(dims) - 1);
        ivec3 stp = ivec3(sgn);
        vec3 next = (vec3(v) + max(vec3(stp), vec3(0.0)) - o) * inv;
        vec3 delta = abs(inv);
        int limit = int(dims.x + dims.y + dims.z) + 3;
        for (int i = 0; i < limit && a < 0.99; ++i) {
            if (any(lessThan(v, ivec3(0))) || any(greaterThanEqual(v, ivec3(dims)))) break;
            vec3 uvw = (vec3(v) + 0.5) / dims;
            // A clipmap's levels are stacked along z: level 0 is the first of pad.w.
            if (push.t.pad.w > 0.5) uvw.z /= push.t.pad.w;
            vec4 s = gi_sample(gi_volume, uvw, level, d);
            c += (1.0 - a) * s.rgb;
            a += (1.0 - a) * clamp(s.a, 0.0, 1.0);
            if (next.x < next.y && next.x < next.z) {
                v.x += stp.x;
                next.x += delta.x;
            } else if (next.y < next.z) {
                v.y += stp.y;
                next.y += delta.y;
            } else {
                v.z += stp.z;
                next.z += delta.z;
            }
        }
    }
    imageStore(hdr_out, p, vec4(finite_or_zero(c), 1.0));
}

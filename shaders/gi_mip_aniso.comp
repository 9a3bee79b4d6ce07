#version 460
#extension GL_GOOGLE_include_directive : require
// One level of one of the GI radiance volume's six directional mip chains (anisotropic voxels:
// Crassin, Neyret, Sainz, Green and Eisemann, "Interactive Indirect Illumination Using Voxel
// Cone Tracing", 2011, section 5.2). For light gathered by a cone travelling along +axis or
// -axis, a coarse texel is what that cone sees through its 2x2x2 children: along the axis the
// near child is composited over the far one (premultiplied: c = c0 + (1 - a0) c1,
// a = a0 + (1 - a0) a1), and the four columns across the axis are averaged. A wall one voxel
// thick thus stays opaque face on, with its own radiance, where the isotropic mean dilutes it.
// The source is mip 0 of the isotropic volume (for level 1) or the level above of the same
// chain; texels beyond the source's edge are empty.
// WITH_FACING (level 1, from mip 0): a voxel's light is seen only from the side its surface
// faces. A cone travelling along d sees a voxel with normal n at its radiance times
// clamp(1 + 2 dot(n, -d), 0, 1): all of it face on and edge on, none from behind (from 60
// degrees behind the surface's plane on). Without it a thin sunlit ledge is as bright seen from
// below as from above, and the shadowed wall under it gathers the ledge's sunlit top (the
// open views' over-bright indirect light). Voxels whose normals averaged out (both sides of a
// thin surface) are seen from every side. The opacity is kept: the back still blocks.
layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(set = 0, binding = 0) uniform sampler3D src_mip;
layout(set = 0, binding = 1, rgba16f) uniform writeonly image3D dst_mip;
#ifdef WITH_FACING
#include "voxel.glsl"
layout(set = 0, binding = 2, r32ui) uniform readonly uimage3D normal_volume;
#endif
layout(push_constant) uniform PushBlock { ivec4 dir; } push;  // x: axis (0..2), y: +1 / -1

vec4 fetch(ivec3 q, ivec3 size) {
    if (any(greaterThanEqual(q, size))) return vec4(0.0);
    vec4 t = texelFetch(src_mip, q, 0);
#ifdef WITH_FACING
    vec3 n = avg_value(imageLoad(normal_volume, q).r) * 2.0 - 1.0;
    float len = length(n);
    if (len >= 0.3) {
        // -d is the negative travel direction: the axis' unit vector times -sign.
        float facing = -float(push.dir.y) * n[clamp(push.dir.x, 0, 2)] / len;
        t.rgb *= clamp(1.0 + 2.0 * facing, 0.0, 1.0);
    }
#endif
    return t;
}

void main() {
    ivec3 p = ivec3(gl_GlobalInvocationID);
    ivec3 size = imageSize(dst_mip);
    if (any(greaterThanEqual(p, size))) return;
    ivec3 src = textureSize(src_mip, 0);
    int axis = clamp(push.dir.x, 0, 2);
    int u = (axis + 1) % 3;
    int v = (axis + 2) % 3;
    vec4 sum = vec4(0.0);
    for (int k = 0; k < 4; ++k) {
        ivec3 near_q = 2 * p;
        near_q[u] += k & 1;
        near_q[v] += k >> 1;
        ivec3 far_q = near_q;
        // Travelling along -axis the child at the higher coordinate is met first.
        if (push.dir.y < 0) near_q[axis] += 1; else far_q[axis] += 1;
        vec4 a = fetch(near_q, src);
        vec4 b = fetch(far_q, src);
        float t = 1.0 - clamp(a.a, 0.0, 1.0);
        sum += vec4(a.rgb + t * b.rgb, a.a + t * b.a);
    }
    imageStore(dst_mip, p, sum * 0.25);
}

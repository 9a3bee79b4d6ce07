#version 460
// GPU voxelizer, fragment stage: one fragment = one voxel column along the triangle's dominant
// axis. The depth range of the triangle's plane over the (slightly inflated) pixel square,
// clipped to the triangle's own depth bounds, gives the candidate voxels; each is tested with the
// separating-axis triangle/box test (Akenine-Moeller 2001, closed boxes, see voxel.glsl), so the
// set written is a superset of the CPU voxelizer's exact set. Hits average colour (base-colour
// texture x factor) and the world normal into R32_UINT 3D images with compare-and-swap.
#extension GL_GOOGLE_include_directive : require
#include "gpu_types.glsl"
#include "voxel.glsl"

layout(push_constant) uniform PushBlock { VoxelizePush p; } push;
layout(set = 0, binding = 0, r32ui) uniform coherent volatile uimage3D color_volume;
layout(set = 0, binding = 1, r32ui) uniform coherent volatile uimage3D normal_volume;
layout(set = 1, binding = 0) uniform sampler2D base_color_map;

layout(location = 0) flat in vec3 g_a;
layout(location = 1) flat in vec3 g_b;
layout(location = 2) flat in vec3 g_c;
layout(location = 3) flat in vec4 g_rect;
layout(location = 4) flat in uint g_axis;
layout(location = 5) flat in vec4 g_uv_ab;
layout(location = 6) flat in vec2 g_uv_c;
layout(location = 7) flat in vec3 g_normal;

// Barycentric weights of the point of the triangle's plane nearest to p, clamped into the triangle.
vec3 barycentric(vec3 p) {
    vec3 e0 = g_b - g_a;
    vec3 e1 = g_c - g_a;
    vec3 d = p - g_a;
    float d00 = dot(e0, e0), d01 = dot(e0, e1), d11 = dot(e1, e1);
    float d20 = dot(d, e0), d21 = dot(d, e1);
    float den = d00 * d11 - d01 * d01;
    if (!(abs(den) > 1e-12)) return vec3(1.0, 0.0, 0.0);
    float v = clamp((d11 * d20 - d01 * d21) / den, 0.0, 1.0);
    float w = clamp((d00 * d21 - d01 * d20) / den, 0.0, 1.0 - v);
    return vec3(1.0 - v - w, v, w);
}

void main() {
    vec2 px = floor(gl_FragCoord.xy);
    if (px.x + 1.0 < g_rect.x || px.y + 1.0 < g_rect.y || px.x > g_rect.z || px.y > g_rect.w) return;
    uint axis = g_axis;
    float eps = push.p.origin.w;
    ivec3 dims = ivec3(push.p.dims.xyz);
    ivec3 dq = ivec3(to_axis(vec3(dims), axis));
    if (px.x >= float(dq.x) || px.y >= float(dq.y)) return;
    vec3 a = to_axis(g_a, axis);
    vec3 b = to_axis(g_b, axis);
    vec3 c = to_axis(g_c, axis);
    vec3 n = cross(b - a, c - a);
    float wlo = min(a.z, min(b.z, c.z));
    float whi = max(a.z, max(b.z, c.z));
    float h = 0.5 + eps;
    if (abs(n.z) > 0.0) {
        // w(u, v) on the plane; over the square centre +- h its range is centre +- h (|du| + |dv|).
        vec2 centre = px + 0.5;
        float wc = a.z - (n.x * (centre.x - a.x) + n.y * (centre.y - a.y)) / n.z;
        float dw = h * (abs(n.x) + abs(n.y)) / abs(n.z);
        wlo = max(wlo, wc - dw);
        whi = min(whi, wc + dw);
    }
    // Voxel k spans [k, k+1]; generous slack: the box test below decides.
    int k0 = max(int(ceil(wlo - 0.01 - eps)) - 1, 0);
    int k1 = min(int(floor(whi + 0.01 + eps)), dq.z - 1);
    vec3 col = vec3(0.0);
    bool have_col = false;
    for (int k = k0; k <= k1; ++k) {
        ivec3 v = from_axis_i(ivec3(ivec2(px), k), axis);
        if (any(lessThan(v, ivec3(0))) || any(greaterThanEqual(v, dims))) continue;
        vec3 centre = vec3(v) + 0.5;
        if (!tri_box_overlap(g_a, g_b, g_c, centre, vec3(h))) continue;
        if (!have_col) {
            vec4 base = push.p.base_color;
            if (push.p.flags.x != 0u) {
                vec3 w = barycentric(centre);
                vec2 uv = w.x * g_uv_ab.xy + w.y * g_uv_ab.zw + w.z * g_uv_c;
                base *= textureLod(base_color_map, uv, 0.0);
            }
            col = base.rgb;
            have_col = true;
        }
        VOXEL_ATOMIC_AVG(color_volume, v, col);
        VOXEL_ATOMIC_AVG(normal_volume, v, g_normal * 0.5 + 0.5);
    }
}

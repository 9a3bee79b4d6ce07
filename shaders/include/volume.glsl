// Voxel volume helpers shared by volume_march, volume_accum and voxel_raster: set 1 (the volume
// and its occupancy), the push constants, volume-space rays and the cell-skipping DDA.
// Volume space: voxel v covers [v, v+1]; camera-relative world = origin + R (v * voxel_size),
// R the world-from-volume axes (volume_axes.glsl). A ray is o + d t in volume space and
// dir * t camera-relative (the same t), t = 1 at the near plane.
#ifndef VOLUME_GLSL
#define VOLUME_GLSL
#extension GL_GOOGLE_include_directive : require
#include "gbuffer.glsl"
#include "volume_axes.glsl"

// The volume (RGBA8 sRGB colour, alpha 0 = empty; or R16 scalar 0..1), and the maximum of the
// occupancy value over each 8^3 brick (dilated by one voxel, so trilinear samples are covered)
// and over each 32^3 cell.
layout(set = 1, binding = 0) uniform sampler3D volume_tex;
layout(set = 1, binding = 1) uniform sampler3D brick_tex;
layout(set = 1, binding = 2) uniform sampler3D coarse_tex;
#ifndef VOLUME_NO_PAGES
// A bricked volume (VOLUME_BRICKED): volume_tex is the brick atlas and this the page table,
// one texel per PAGE^3 brick: its atlas slot (slots of PAGE_SLOT^3 texels, x fastest), or < 0
// when the brick is not resident (nothing visible in it, or not uploaded: reads as 0).
layout(set = 1, binding = 3) uniform sampler3D page_tex;
#endif
layout(push_constant) uniform VolumePushBlock { VolumePush v; } push;

const int BRICK = 8;
const int COARSE = 32;
const float BIG = 1e30;

bool volume_is_scalar() { return (push.v.dims.w & VOLUME_SCALAR) != 0u; }

// World-from-volume axes (orthonormal columns).
mat3 volume_axes() { return volume_axes_of(push.v); }

// A direction from the volume's axes to the world's, and back (R is orthonormal).
vec3 volume_to_world(vec3 v) { return volume_axes() * v; }
vec3 world_to_volume(vec3 v) { return transpose(volume_axes()) * v; }

// The camera-relative ray dir * t in volume space (voxel units): origin o, direction d.
void volume_ray(vec3 dir, out vec3 o, out vec3 d) {
    vec3 vs = push.v.voxel_size.xyz;
    o = world_to_volume(-push.v.origin.xyz) / vs;
    d = world_to_volume(dir) / vs;
}

#ifndef VOLUME_NO_PAGES
const int PAGE = 32;
const int PAGE_SLOT = PAGE + 2;

bool volume_is_bricked() { return (push.v.dims.w & VOLUME_BRICKED) != 0u; }

// Atlas texel offset of the slot of brick b (volume-space brick coordinates), or false when
// the brick is not resident.
bool page_slot(ivec3 b, out ivec3 base) {
    float s = texelFetch(page_tex, b, 0).r;
    if (s < 0.0) return false;
    int i = int(s);
    ivec3 n = textureSize(volume_tex, 0) / PAGE_SLOT;
    base = ivec3(i % n.x, (i / n.x) % n.y, i / (n.x * n.y)) * PAGE_SLOT;
    return true;
}

// The scalar of voxel v (inside the volume) through the page table.
float bricked_fetch(ivec3 v) {
    ivec3 b = v / PAGE;
    ivec3 base;
    if (!page_slot(b, base)) return 0.0;
    return texelFetch(volume_tex, base + 1 + (v - b * PAGE), 0).r;
}

// The trilinear sample at volume-space point p (clamp to edge, as the unbricked texture):
// from the slot of the brick holding p, whose one-texel apron covers the filter's footprint.
float bricked_sample(vec3 p) {
    ivec3 dims = ivec3(push.v.dims.xyz);
    vec3 q = clamp(p, vec3(0.5), vec3(dims) - 0.5);
    ivec3 b = clamp(ivec3(floor(q / float(PAGE))), ivec3(0), (dims - 1) / PAGE);
    ivec3 base;
    if (!page_slot(b, base)) return 0.0;
    vec3 a = vec3(base) + 1.0 + (q - vec3(b * PAGE));
    return texture(volume_tex, a / vec3(textureSize(volume_tex, 0))).r;
}
#endif

// The value occupancy is decided on: alpha (colour) or the scalar.
float voxel_value(ivec3 v) {
#ifndef VOLUME_NO_PAGES
    if (volume_is_bricked()) return bricked_fetch(v);
#endif
    vec4 t = texelFetch(volume_tex, v, 0);
    return volume_is_scalar() ? t.r : t.a;
}

// Solid means value >= this: the iso value for scalars, any alpha for colours.
float solid_threshold() { return volume_is_scalar() ? push.v.params.x : 0.5 / 255.0; }

// Camera-relative direction through uv, scaled so that t = 1 is on the near plane.
vec3 pixel_ray(mat4 inv_view_proj, vec2 uv) { return reconstruct_position(inv_view_proj, uv, 1.0); }

// Slab test against the box [lo, hi] (volume space) from t = 1 (near plane): entry/exit t and
// the entry axis (-1 when the ray starts inside). Zero direction components never divide.
bool box_interval(vec3 o, vec3 d, vec3 lo, vec3 hi, out float t0, out float t1, out int axis) {
    t0 = 1.0;
    t1 = BIG;
    axis = -1;
    for (int k = 0; k < 3; ++k) {
        if (d[k] == 0.0) {
            if (o[k] < lo[k] || o[k] > hi[k]) return false;
            continue;
        }
        float a = (lo[k] - o[k]) / d[k];
        float b = (hi[k] - o[k]) / d[k];
        if (a > b) { float s = a; a = b; b = s; }
        if (a > t0) { t0 = a; axis = k; }
        t1 = min(t1, b);
    }
    return t0 <= t1;
}

bool volume_interval(vec3 o, vec3 d, vec3 dims, out float t0, out float t1, out int axis) {
    return box_interval(o, d, vec3(0.0), dims, t0, t1, axis);
}

// The part of the ray inside the volume's clip box (push clip_box, volume-normalised)
// and on the kept side of the clip plane (dot(n, p / dims) >= w): entry axis 3 means the ray
// enters through the plane.
bool clipped_interval(vec3 o, vec3 d, vec3 dims, out float t0, out float t1, out int axis) {
    vec3 lo = volume_clip_lo(push.v) * dims;
    vec3 hi = volume_clip_hi(push.v) * dims;
    if (!box_interval(o, d, lo, hi, t0, t1, axis)) return false;
    if ((push.v.dims.w & VOLUME_CLIP_PLANE) != 0u) {
        vec3 n = push.v.clip_plane.xyz / dims;
        float f0 = dot(n, o) - push.v.clip_plane.w;
        float f1 = dot(n, d);
        if (f1 == 0.0) {
            if (f0 < 0.0) return false;
        } else {
            float tp = -f0 / f1;
            if (f1 > 0.0 && tp > t0) { t0 = tp; axis = 3; }
            if (f1 < 0.0) t1 = min(t1, tp);
        }
    }
    return t0 <= t1;
}

// Outward normal (camera-relative world) of the clipped solid where the ray enters it through
// `axis` (0..2: a box face, 3: the clip plane).
vec3 entry_normal(vec3 d, int axis, vec3 dims, vec3 vs) {
    vec3 n = vec3(0.0);
    if (axis == 3) return volume_to_world(-normalize(push.v.clip_plane.xyz / (dims * vs)));
    n[axis] = d[axis] > 0.0 ? -1.0 : 1.0;
    return volume_to_world(n);
}

// Voxel containing the point at t on a ray, with the boundary rule of src/voxel/dda.rs: a point
// on a boundary belongs to the voxel the ray moves into.
ivec3 start_voxel(vec3 o, vec3 d, float t, ivec3 dims) {
    vec3 p = o + d * t;
    ivec3 v;
    for (int k = 0; k < 3; ++k) v[k] = clamp(d[k] < 0.0 ? int(ceil(p[k])) - 1 : int(floor(p[k])), 0, dims[k] - 1);
    return v;
}

// Amanatides-Woo step out of the cell of edge s (voxels) that holds voxel v: returns the t where
// the ray leaves it, moves v into the next cell and reports the crossed axis. The crossed axis
// always advances, the others stay inside the old cell, so every call makes progress.
float exit_cell(vec3 o, vec3 d, inout ivec3 v, int s, out int axis) {
    ivec3 c = (v / s) * s;
    vec3 tx;
    for (int k = 0; k < 3; ++k) {
        tx[k] = d[k] > 0.0 ? (float(c[k] + s) - o[k]) / d[k] : (d[k] < 0.0 ? (float(c[k]) - o[k]) / d[k] : BIG);
    }
    axis = tx.x <= tx.y && tx.x <= tx.z ? 0 : (tx.y <= tx.z ? 1 : 2);
    float t = tx[axis];
    vec3 p = o + d * t;
    ivec3 nv;
    for (int k = 0; k < 3; ++k) nv[k] = clamp(int(floor(p[k])), c[k], c[k] + s - 1);
    nv[axis] = d[axis] > 0.0 ? c[axis] + s : c[axis] - 1;
    v = nv;
    return t;
}

bool inside(ivec3 v, ivec3 dims) { return all(greaterThanEqual(v, ivec3(0))) && all(lessThan(v, dims)); }

// Cell edge the march may skip at v: 32 or 8 when that coarse cell / brick holds nothing
// >= threshold, else 1.
int skip_size(ivec3 v, float threshold) {
    if (texelFetch(coarse_tex, v / COARSE, 0).r < threshold) return COARSE;
    if (texelFetch(brick_tex, v / BRICK, 0).r < threshold) return BRICK;
    return 1;
}

// First voxel with value >= threshold along the ray from t0 (entry axis axis0), within
// max_steps voxel / brick / coarse steps. The occupancy of the current brick is fetched once
// per brick, not per voxel step.
bool march_first(vec3 o, vec3 d, float t0, float t_end, int axis0, float threshold, int max_steps, out float t_hit, out ivec3 cell, out int axis) {
    ivec3 dims = ivec3(push.v.dims.xyz);
    ivec3 v = start_voxel(o, d, t0, dims);
    float t = t0;
    axis = axis0;
    t_hit = t0;
    cell = v;
    ivec3 brick = ivec3(-1);
    int s = 1;
    for (int i = 0; i < max_steps; ++i) {
        if (!inside(v, dims) || t > t_end) return false;
        if (v / BRICK != brick) {
            brick = v / BRICK;
            s = skip_size(v, threshold);
        }
        if (s == 1 && voxel_value(v) >= threshold) {
            t_hit = t;
            cell = v;
            return true;
        }
        int a;
        float tn = exit_cell(o, d, v, s, a);
        t = max(t, tn);
        axis = a;
    }
    return false;
}

// Albedo of solid voxels of a scalar volume: the transfer function's colour at the iso value
// (computed on the CPU from the same table volume_accum samples), in 0..1.
vec3 scalar_albedo() { return push.v.iso_color.rgb; }

#ifdef VOLUME_GBUFFER_OUT
layout(location = 0) out vec2 o_normal;
layout(location = 1) out vec4 o_albedo;
layout(location = 2) out vec4 o_material;
layout(location = 3) out vec4 o_emissive;
// Still in the world: no motion of their own (TAA reprojects them with the camera).
layout(location = 4) out vec4 o_motion;

// Voxels are diffuse with a little specular (shininess 16, roughness 0.8, no metal, no AO map).
void write_voxel_gbuffer(vec3 n, vec3 albedo) {
    if ((push.v.dims.w & VOLUME_SHOW_NORMALS) != 0u) albedo = n * 0.5 + 0.5;
    o_normal = encode_normal(n);
    o_albedo = vec4(clamp(albedo, 0.0, 1.0), 0.1);
    o_material = vec4(encode_shininess(16.0), 0.0, 0.8, 1.0);
    o_emissive = vec4(0.0, 0.0, 0.0, 1.0);
    o_motion = vec4(0.0);
}
#endif
#endif

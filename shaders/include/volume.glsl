// Voxel volume helpers shared by volume_march, volume_accum and voxel_raster: set 1 (the volume
// and its occupancy), the push constants, volume-space rays and the cell-skipping DDA.
// Volume space: voxel v covers [v, v+1]; camera-relative world = origin + v * voxel_size. A ray
// is o + d t in volume space and dir * t camera-relative (the same t), t = 1 at the near plane.
#ifndef VOLUME_GLSL
#define VOLUME_GLSL
#extension GL_GOOGLE_include_directive : require
#include "gbuffer.glsl"

// The volume (RGBA8 sRGB colour, alpha 0 = empty; or R16 scalar 0..1), and the maximum of the
// occupancy value over each 8^3 brick (dilated by one voxel, so trilinear samples are covered)
// and over each 32^3 cell.
layout(set = 1, binding = 0) uniform sampler3D volume_tex;
layout(set = 1, binding = 1) uniform sampler3D brick_tex;
layout(set = 1, binding = 2) uniform sampler3D coarse_tex;
layout(push_constant) uniform VolumePushBlock { VolumePush v; } push;

const int BRICK = 8;
const int COARSE = 32;
const float BIG = 1e30;

bool volume_is_scalar() { return (push.v.dims.w & VOLUME_SCALAR) != 0u; }

// The value occupancy is decided on: alpha (colour) or the scalar.
float voxel_value(ivec3 v) {
    vec4 t = texelFetch(volume_tex, v, 0);
    return volume_is_scalar() ? t.r : t.a;
}

// Solid means value >= this: the iso value for scalars, any alpha for colours.
float solid_threshold() { return volume_is_scalar() ? push.v.params.x : 0.5 / 255.0; }

// Camera-relative direction through uv, scaled so that t = 1 is on the near plane.
vec3 pixel_ray(mat4 inv_view_proj, vec2 uv) { return reconstruct_position(inv_view_proj, uv, 1.0); }

// Slab test against [0, dims] from t = 1 (near plane): entry/exit t and the entry axis (-1 when
// the ray starts inside). Zero direction components never divide.
bool volume_interval(vec3 o, vec3 d, vec3 dims, out float t0, out float t1, out int axis) {
    t0 = 1.0;
    t1 = BIG;
    axis = -1;
    for (int k = 0; k < 3; ++k) {
        if (d[k] == 0.0) {
            if (o[k] < 0.0 || o[k] > dims[k]) return false;
            continue;
        }
        float a = (0.0 - o[k]) / d[k];
        float b = (dims[k] - o[k]) / d[k];
        if (a > b) { float s = a; a = b; b = s; }
        if (a > t0) { t0 = a; axis = k; }
        t1 = min(t1, b);
    }
    return t0 <= t1;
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
bool march_first(vec3 o, vec3 d, float t0, int axis0, float threshold, int max_steps, out float t_hit, out ivec3 cell, out int axis) {
    ivec3 dims = ivec3(push.v.dims.xyz);
    ivec3 v = start_voxel(o, d, t0, dims);
    float t = t0;
    axis = axis0;
    t_hit = t0;
    cell = v;
    ivec3 brick = ivec3(-1);
    int s = 1;
    for (int i = 0; i < max_steps; ++i) {
        if (!inside(v, dims)) return false;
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

// Transfer function: colour and opacity per voxel of travel for a normalised value.
vec4 transfer(float x) {
    float lo = push.v.tf_lo.a;
    float hi = max(push.v.tf_hi.a, lo + 1e-4);
    float s = clamp((x - lo) / (hi - lo), 0.0, 1.0);
    float a = x <= lo ? 0.0 : s * push.v.params.w;
    return vec4(mix(push.v.tf_lo.rgb, push.v.tf_hi.rgb, s), a);
}

// Albedo of solid voxels of a scalar volume: the transfer colour at the iso value, in 0..1.
vec3 scalar_albedo() {
    vec3 c = transfer(push.v.params.x).rgb;
    return c / max(max(c.r, max(c.g, c.b)), 1.0);
}

#ifdef VOLUME_GBUFFER_OUT
layout(location = 0) out vec2 o_normal;
layout(location = 1) out vec4 o_albedo;
layout(location = 2) out vec4 o_material;
layout(location = 3) out vec4 o_emissive;

// Voxels are diffuse with a little specular (shininess 16, roughness 0.8, no metal, no AO map).
void write_voxel_gbuffer(vec3 n, vec3 albedo) {
    if ((push.v.dims.w & VOLUME_SHOW_NORMALS) != 0u) albedo = n * 0.5 + 0.5;
    o_normal = encode_normal(n);
    o_albedo = vec4(clamp(albedo, 0.0, 1.0), 0.1);
    o_material = vec4(encode_shininess(16.0), 0.0, 0.8, 1.0);
    o_emissive = vec4(0.0, 0.0, 0.0, 1.0);
}
#endif
#endif

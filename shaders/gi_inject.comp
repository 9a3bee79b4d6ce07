#version 460
// GI injection (render::gi): per voxel of the scene voxelization (the GPU voxelizer's packed
// R32_UINT colour / normal volumes) the direct diffuse light of every light (directional, point,
// spot; the same terms as lighting.comp) x the voxel's albedo, into the radiance volume's mip 0
// (RGBA16F: rgb premultiplied by the opacity, a = opacity 0 or 1). Shadows by a ray march
// through the voxel occupancy towards the light, starting a normal offset away from the voxel;
// with WITH_SHADOW_MAP the sun's static shadow map (the whole scene, as the lighting pass uses
// it) shadows the light that casts it instead, at the voxel centre moved a normal offset out.
// WITH_EMISSION adds the emissive meshes' emitted radiance (the emission volume, packed like the
// colour volume, scaled by pad.x).
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "voxel.glsl"
#include "light_tiles.glsl"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(set = 0, binding = 0) uniform FrameBlock { FrameConstants f; } frame;
layout(set = 0, binding = 1, std430) readonly buffer LightBlock { GpuLight l[]; } lights;
layout(set = 0, binding = 2, r32ui) uniform readonly uimage3D color_volume;
layout(set = 0, binding = 3, r32ui) uniform readonly uimage3D normal_volume;
layout(set = 0, binding = 4, rgba16f) uniform writeonly image3D radiance_out;

#ifdef WITH_SHADOW_MAP
layout(set = 0, binding = 5) uniform ShadowBlock { ShadowConstants s; } shadow;
layout(set = 0, binding = 6) uniform sampler2D shadow_map;
#endif

#ifdef WITH_EMISSION
layout(set = 0, binding = 7, r32ui) uniform readonly uimage3D emission_volume;
#endif

layout(push_constant) uniform PushBlock {
    vec4 origin;  // xyz: volume corner relative to the camera; w: voxel size
    uvec4 dims;   // xyz: voxels; w: light count
    vec4 params;  // x: shadow-ray normal offset (voxels), y: shadow ray start (voxels), z: max shadow steps
    vec4 pad;     // x: the emission volume's scale
} push;

bool occupied(ivec3 v) {
    if (any(lessThan(v, ivec3(0))) || any(greaterThanEqual(v, ivec3(push.dims.xyz)))) return false;
    return imageLoad(color_volume, v).r != 0u;
}

// 1 when the segment from voxel-space point `o` along `l` (for `len` voxels) leaves the volume
// or reaches the light without entering an occupied voxel other than `self_v`.
float shadow_ray(vec3 o, vec3 l, float len, ivec3 self_v) {
    int steps = int(push.params.z);
    float t = push.params.y;
    for (int i = 0; i < steps && t < len; ++i) {
        ivec3 v = ivec3(floor(o + l * t));
        if (any(lessThan(v, ivec3(-1))) || any(greaterThan(v, ivec3(push.dims.xyz)))) return 1.0;
        if (v != self_v && occupied(v)) return 0.0;
        t += 0.5;
    }
    return 1.0;
}

#ifdef WITH_SHADOW_MAP
// Lit fraction of camera-relative `pos` in the static map (atlas cell 0): 3x3 taps one texel
// apart, as the lighting pass's PCF, scaled by the shadow strength.
float map_visibility(vec3 pos) {
    vec4 lp = shadow.s.light_view_proj * vec4(pos + shadow.s.camera_offset.xyz, 1.0);
    if (lp.w <= 0.0) return 1.0;
    vec3 ndc = lp.xyz / lp.w;
    vec2 uv = ndc.xy * 0.5 + 0.5;
    if (any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0))) || ndc.z >= 1.0) return 1.0;
    float cells = max(shadow.s.cascade.z, 1.0);
    uv.x /= cells;
    float lo = 0.5 * shadow.s.texel.x, hi = 1.0 / cells - 0.5 * shadow.s.texel.x;
    float lit = 0.0;
    for (int y = -1; y <= 1; ++y) {
        for (int x = -1; x <= 1; ++x) {
            vec2 t = uv + vec2(x, y) * shadow.s.texel.xy;
            t.x = clamp(t.x, lo, hi);
            lit += ndc.z <= texture(shadow_map, t).r ? 1.0 : 0.0;
        }
    }
    return 1.0 - shadow.s.params.x * (1.0 - lit / 9.0);
}
#endif

void main() {
    ivec3 v = ivec3(gl_GlobalInvocationID);
    if (any(greaterThanEqual(v, ivec3(push.dims.xyz)))) return;
    // A clipmap level's texels in the stacked radiance image start at z = pad.y.
    ivec3 out_v = v + ivec3(0, 0, int(push.pad.y));
    uint c = imageLoad(color_volume, v).r;
    if (c == 0u) {
        imageStore(radiance_out, out_v, vec4(0.0));
        return;
    }
    vec3 albedo = avg_value(c);
    vec3 n = avg_value(imageLoad(normal_volume, v).r) * 2.0 - 1.0;
    float nlen = length(n);
    // Both sides of a thin surface averaged out: lit from either side.
    bool two_sided = nlen < 0.3;
    n = two_sided ? vec3(0.0, 1.0, 0.0) : n / nlen;
    float vs = push.origin.w;
    vec3 centre = vec3(v) + 0.5;
    vec3 pos = push.origin.xyz + centre * vs;  // camera-relative, as the lights
    vec3 o = centre + (two_sided ? vec3(0.0) : n * push.params.x);
    vec3 radiance = vec3(0.0);
    for (uint i = 0u; i < push.dims.w; ++i) {
        GpuLight L = lights.l[i];
        uint kind = uint(L.position.w);
        vec3 l;
        float atten = 1.0;
        float len = 1e9;
        if (kind == LIGHT_DIRECTIONAL) {
            l = -normalize(L.direction.xyz);
        } else {
            vec3 d = L.position.xyz - pos;
            float dist = length(d);
            l = d / max(dist, 1e-6);
            len = dist / vs;
            atten = range_window(dist, L.ambient.w) / (1.0 + L.attenuation.x * dist + L.attenuation.y * dist * dist);
            if (kind == LIGHT_SPOT) atten *= smoothstep(L.attenuation.w, L.attenuation.z, dot(-l, normalize(L.direction.xyz)));
            if (atten <= 0.0) continue;
        }
        float ndl = two_sided ? abs(dot(n, l)) : max(dot(n, l), 0.0);
        if (ndl <= 0.0) continue;
#ifdef WITH_SHADOW_MAP
        float vis = float(i) == shadow.s.camera_offset.w ? map_visibility(push.origin.xyz + o * vs) : shadow_ray(o, l, len, v);
#else
        float vis = shadow_ray(o, l, len, v);
#endif
        radiance += atten * L.direction.w * vis * L.diffuse.rgb * albedo * ndl;
    }
#ifdef WITH_EMISSION
    uint e = imageLoad(emission_volume, v).r;
    if (e != 0u) radiance += avg_value(e) * push.pad.x;
#endif
    imageStore(radiance_out, out_v, vec4(finite_or_zero(radiance), 1.0));
}

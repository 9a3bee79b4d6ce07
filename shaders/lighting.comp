#version 460
// Lighting pass, compiled once per valid feature key (src/shaders/variants.rs: WITH_SHADOWS,
// WITH_SHADOW_ATLAS, WITH_AO, WITH_TILES, WITH_IBL, WITH_GI defined or not; render::passes::lighting::LightingFeatures):
// a disabled feature has no binding at all (no dummy images).
// Deferred Blinn-Phong (or Phong, as the original engine) or Cook-Torrance PBR (brdf.glsl) over
// every light, or with WITH_TILES over the pixel's tile list (light_cull.comp); positions from
// depth.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "gbuffer.glsl"
#include "brdf.glsl"
#include "light_tiles.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform FrameBlock { FrameConstants f; } frame;
layout(set = 0, binding = 1, std430) readonly buffer LightBlock { GpuLight l[]; } lights;
layout(set = 0, binding = 2) uniform sampler2D depth_tex;
layout(set = 0, binding = 3) uniform sampler2D normal_tex;
layout(set = 0, binding = 4) uniform sampler2D albedo_tex;
layout(set = 0, binding = 5) uniform sampler2D material_tex;
layout(set = 0, binding = 6) uniform sampler2D emissive_tex;
layout(set = 0, binding = 7, rgba16f) uniform writeonly image2D hdr_out;
#ifdef WITH_SHADOWS
layout(set = 0, binding = 8) uniform ShadowBlock { ShadowConstants s; } shadow;
layout(set = 0, binding = 9) uniform sampler2D shadow_map;

// Cascade that shaded this pixel (-1: none / the static map), for the cascades xray.
int g_cascade = -1;

// Lit fraction (before strength) in atlas cell `c` of `count` (one cell: the static map):
// PCF over (2r+1)^2 taps, optionally rotated per pixel, taps clamped inside the cell.
float shadow_lit(mat4 m, uint c, uint count, vec3 p, ivec2 pixel) {
    vec4 lp = m * vec4(p, 1.0);
    if (lp.w <= 0.0) return 1.0;
    vec3 ndc = lp.xyz / lp.w;
    vec2 uv = ndc.xy * 0.5 + 0.5;
    if (any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0))) || ndc.z >= 1.0) return 1.0;
    float n = float(count);
    uv.x = (uv.x + float(c)) / n;
    float lo = float(c) / n + 0.5 * shadow.s.texel.x;
    float hi = float(c + 1u) / n - 0.5 * shadow.s.texel.x;
    int r = int(shadow.s.params.y);
    float a = shadow.s.params.z > 0.5 ? fract(sin(dot(vec2(pixel), vec2(12.9898, 78.233))) * 43758.5453) * 6.2831853 : 0.0;
    mat2 rot = mat2(cos(a), sin(a), -sin(a), cos(a));
    float lit = 0.0;
    float taps = 0.0;
    for (int y = -r; y <= r; ++y) {
        for (int x = -r; x <= r; ++x) {
            vec2 t = uv + rot * vec2(x, y) * shadow.s.texel.xy;
            t.x = clamp(t.x, lo, hi);
            lit += ndc.z <= texture(shadow_map, t).r ? 1.0 : 0.0;
            taps += 1.0;
        }
    }
    return lit / taps;
}

mat4 cascade_matrix(uint c) {
    return c == 0u ? shadow.s.light_view_proj : shadow.s.cascade_view_proj[min(c, 3u) - 1u];
}

// Fraction of the shadow light reaching `pos` (camera-relative): the static map, or the
// cascade whose depth range holds the pixel's view depth, blended into the next cascade over
// the last `blend` fraction of its range.
float shadow_visibility(vec3 pos, vec3 n, ivec2 pixel) {
    vec3 p = pos + shadow.s.camera_offset.xyz;
    uint count = uint(shadow.s.cascade.x);
    uint cells = uint(shadow.s.cascade.z);
#ifdef WITH_SHADOW_ATLAS
    if (count <= 1u)
#endif
    {
        // The static map (or a single cascade). Without WITH_SHADOW_ATLAS the cascade and spot
        // code below is not compiled: on llvmpipe its dynamically indexed arrays made the
        // lighting pass ~2x slower even when it never ran.
        float lit = shadow_lit(shadow.s.light_view_proj, 0u, cells, p + n * shadow.s.params.w, pixel);
        return 1.0 - shadow.s.params.x * (1.0 - lit);
    }
#ifdef WITH_SHADOW_ATLAS
    // View axis (also for orthographic viewing cameras): near plane to a plane further out.
    vec3 fwd = normalize(reconstruct_position(frame.f.inv_view_proj, vec2(0.5), 0.5) - reconstruct_position(frame.f.inv_view_proj, vec2(0.5), 1.0));
    float z = dot(pos, fwd);
    uint c = 0u;
    while (c < count && z > shadow.s.splits[c]) c++;
    if (c >= count) return 1.0;
    g_cascade = int(c);
    float lit = shadow_lit(cascade_matrix(c), c, cells, p + n * shadow.s.cascade_texel[c], pixel);
    float begin = c == 0u ? 0.0 : shadow.s.splits[c - 1u];
    float blend_start = shadow.s.splits[c] - shadow.s.cascade.y * (shadow.s.splits[c] - begin);
    if (c + 1u < count && shadow.s.cascade.y > 0.0 && z > blend_start) {
        float next = shadow_lit(cascade_matrix(c + 1u), c + 1u, cells, p + n * shadow.s.cascade_texel[c + 1u], pixel);
        lit = mix(lit, next, (z - blend_start) / max(shadow.s.splits[c] - blend_start, 1e-6));
    }
    return 1.0 - shadow.s.params.x * (1.0 - lit);
#endif
}

// Spot light `i`'s shadow (1 when it has no map): its perspective cell, normal offset growing
// with the distance to the light.
float spot_visibility(uint i, vec3 pos, vec3 n, float dist, ivec2 pixel) {
#ifdef WITH_SHADOW_ATLAS
    uint spots = uint(shadow.s.spot.x);
    for (uint k = 0u; k < spots && k < 4u; ++k) {
        if (shadow.s.spot_lights[k] != float(i)) continue;
        vec3 p = pos + shadow.s.camera_offset.xyz + n * shadow.s.spot_texel[k] * dist;
        float lit = shadow_lit(shadow.s.spot_view_proj[k], uint(shadow.s.spot.y) + k, uint(shadow.s.cascade.z), p, pixel);
        return 1.0 - shadow.s.params.x * (1.0 - lit);
    }
#endif
    return 1.0;
}
#endif
#ifdef WITH_AO
layout(set = 0, binding = 10) uniform sampler2D ao_tex;
#endif
#ifdef WITH_TILES
// Per-tile light lists from light_cull.comp (layout in include/light_tiles.glsl).
layout(set = 0, binding = 11) uniform usampler2D light_tiles;
#endif
#ifdef WITH_IBL
// Image-based lighting (render::passes::ibl): prefiltered specular cube (roughness mips), 9 SH
// irradiance coefficients, split-sum BRDF LUT; replaces the flat scene ambient.
#include "ibl_shade.glsl"
layout(set = 0, binding = 20) uniform sampler2DArray ibl_spec;
layout(set = 0, binding = 21) uniform sampler2D ibl_sh;
layout(set = 0, binding = 22) uniform sampler2D ibl_lut;
#endif

#ifdef WITH_GI
// Voxel cone-traced GI, traced at the trace resolution by gi_trace.comp (and accumulated by
// gi_temporal.comp): rgb irradiance term + a visibility, and the specular cone's radiance.
layout(set = 0, binding = 12) uniform sampler2D gi_diffuse_tex;
layout(set = 0, binding = 13) uniform sampler2D gi_specular_tex;
#endif

#if defined(WITH_IBL) || defined(WITH_GI)
// gi.glsl's GiTrace, for the block's layout: bias.z (strength), bias.w (flags) and pad.x (trace
// scale) are read with GI.
struct GiTrace { vec4 origin; vec4 dims; vec4 cone; vec4 bias; vec4 extra; vec4 pad; };
// One push block (render::passes::lighting::LightingPush): GI's placement, then IBL's params.
layout(push_constant) uniform LightingPushBlock { GiTrace t; IblPush ibl; } lpush;
#endif

// Background until the skybox pass exists: the background colour towards the zenith, paler at
// the horizon, darker below it.
vec3 sky(vec3 dir) {
    // Radiance scale: the background colour is what the zenith shows after tone mapping.
    vec3 bg = frame.f.background.rgb * 2.5;
    vec3 zenith = bg;
    vec3 horizon = mix(bg, vec3(2.2), 0.5);
    vec3 ground = bg * 0.3;
    return dir.y >= 0.0 ? mix(horizon, zenith, pow(dir.y, 0.6)) : mix(horizon, ground, pow(-dir.y, 0.5));
}

#ifdef WITH_GI
// The traced GI at G-buffer pixel `p` (surface `pos`, normal `n`). At full trace resolution
// the trace pixel itself. At half resolution trace pixel q holds G-buffer pixel 2q, and the
// 2x2 trace samples around p are blended with bilinear weights times how well each sample's
// surface matches this one: its distance from this pixel's tangent plane relative to the
// camera distance, and the agreement of the normals (joint bilateral upsampling; Kopf, Cohen,
// Lischinski and Uyttendaele 2007). Where no sample matches, the best-matching one is used.
void gi_upsample(ivec2 p, vec3 pos, vec3 n, out vec4 diffuse, out vec3 specular) {
    int scale = max(int(lpush.t.pad.x), 1);
    if (scale == 1) {
        diffuse = texelFetch(gi_diffuse_tex, p, 0);
        specular = texelFetch(gi_specular_tex, p, 0).rgb;
        return;
    }
    ivec2 tsize = textureSize(gi_diffuse_tex, 0);
    ivec2 full = textureSize(depth_tex, 0);
    vec2 tc = vec2(p) / float(scale);
    ivec2 base = ivec2(floor(tc));
    vec2 f = tc - vec2(base);
    float tol = 0.01 * max(length(pos), 1e-4);
    vec4 dsum = vec4(0.0);
    vec3 ssum = vec3(0.0);
    float wsum = 0.0, best = -1.0;
    ivec2 best_q = clamp(base, ivec2(0), tsize - 1);
    for (int k = 0; k < 4; ++k) {
        ivec2 o = ivec2(k & 1, k >> 1);
        ivec2 q = clamp(base + o, ivec2(0), tsize - 1);
        ivec2 sp = min(q * scale, full - 1);
        float d = texelFetch(depth_tex, sp, 0).r;
        if (d <= 0.0) continue;
        vec3 spos = reconstruct_position(frame.f.inv_view_proj, (vec2(sp) + 0.5) / vec2(full), d);
        vec3 sn = decode_normal(texelFetch(normal_tex, sp, 0).rg);
        float plane = dot(spos - pos, n) / tol;
        float match = exp(-plane * plane) * pow(max(dot(sn, n), 0.0), 8.0);
        if (match > best) {
            best = match;
            best_q = q;
        }
        float w = (o.x == 1 ? f.x : 1.0 - f.x) * (o.y == 1 ? f.y : 1.0 - f.y) * match;
        dsum += w * texelFetch(gi_diffuse_tex, q, 0);
        ssum += w * texelFetch(gi_specular_tex, q, 0).rgb;
        wsum += w;
    }
    if (wsum > 1e-4) {
        diffuse = dsum / wsum;
        specular = ssum / wsum;
    } else {
        diffuse = texelFetch(gi_diffuse_tex, best_q, 0);
        specular = texelFetch(gi_specular_tex, best_q, 0).rgb;
    }
}
#endif

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(hdr_out);
    if (p.x >= size.x || p.y >= size.y) return;
    vec2 uv = (vec2(p) + 0.5) / vec2(size);
    float depth = texelFetch(depth_tex, p, 0).r;
    if (depth <= 0.0) {
        // Reverse-Z infinite far: depth 0 is the background; w = 0 gives the view direction.
        vec4 d = frame.f.inv_view_proj * vec4(uv * 2.0 - 1.0, 0.0, 1.0);
        // The GI xrays (DebugChannel::Gi, GiVoxels) show no sky.
        bool gi_xray = frame.f.counts.z == 32u || frame.f.counts.z == 33u;
        imageStore(hdr_out, p, vec4(gi_xray ? vec3(0.0) : sky(normalize(d.xyz)), 1.0));
        return;
    }
    vec3 pos = reconstruct_position(frame.f.inv_view_proj, uv, depth);
    vec3 n = decode_normal(texelFetch(normal_tex, p, 0).rg);
    vec4 alb = texelFetch(albedo_tex, p, 0);
    vec4 mat = texelFetch(material_tex, p, 0);
    vec3 albedo = alb.rgb;
    float spec_intensity = alb.a;
    float shininess = decode_shininess(mat.r);
    float ao = mat.a;
#ifdef WITH_AO
    ao *= texture(ao_tex, uv).r;
#endif
    vec3 v = normalize(-pos);
    bool phong = frame.f.counts.y == 1u;
    if (frame.f.counts.y == 2u) {
        // Lighting switched off: unlit albedo + emissive.
        imageStore(hdr_out, p, vec4(finite_or_zero(albedo + texelFetch(emissive_tex, p, 0).rgb), 1.0));
        return;
    }

    // Shading 3: Cook-Torrance metallic-roughness (include/brdf.glsl) from the G-buffer's
    // albedo, metallic (material.g) and roughness (material.b).
    bool pbr = frame.f.counts.y == 3u;
    float metallic = mat.g;
    float roughness = mat.b;
    vec3 amb_response = pbr ? pbr_ambient(albedo, metallic) : albedo;
#ifdef WITH_GI
    // Indirect light by cone tracing; its visibility (cone-traced AO) darkens the ambient terms.
    vec3 gi_indirect = vec3(0.0);
    {
        vec4 gd;
        vec3 gs;
        gi_upsample(p, pos, n, gd, gs);
        uint gflags = uint(lpush.t.bias.w);
        if ((gflags & 1u) != 0u) ao *= gd.a;
        gi_indirect = amb_response * gd.rgb;
        if ((gflags & 2u) != 0u) {
            vec3 f0 = pbr ? mix(vec3(0.04), albedo, metallic) : vec3(spec_intensity);
            gi_indirect += f0 * gs;
        }
        gi_indirect *= lpush.t.bias.z;
    }
#endif
    vec3 color = frame.f.ambient.rgb * amb_response * ao;
#ifdef WITH_IBL
    color = ao * (pbr ? ibl_pbr(ibl_spec, ibl_sh, ibl_lut, lpush.ibl.params, n, v, albedo, metallic, roughness)
                      : ibl_lambert(ibl_sh, lpush.ibl.params, n, albedo));
#endif
    uint count = frame.f.counts.x;
#ifdef WITH_TILES
    ivec2 tile = (p / TILE_SIZE) * TILE_SIZE;
    uint listed = texelFetch(light_tiles, tile, 0).r;
    if (listed != TILE_OVERFLOW) count = listed;
#endif
    for (uint k = 0u; k < count; ++k) {
        uint i = k;
#ifdef WITH_TILES
        if (listed != TILE_OVERFLOW) i = texelFetch(light_tiles, tile_texel(tile, k + 1u), 0).r;
#endif
        GpuLight L = lights.l[i];
        uint kind = uint(L.position.w);
        vec3 l;
        float atten = 1.0;
        if (kind == LIGHT_DIRECTIONAL) {
            l = -normalize(L.direction.xyz);
        } else {
            vec3 d = L.position.xyz - pos;
            float dist = length(d);
            l = d / max(dist, 1e-6);
            atten = range_window(dist, L.ambient.w) / (1.0 + L.attenuation.x * dist + L.attenuation.y * dist * dist);
            if (kind == LIGHT_SPOT) {
                float c = dot(-l, normalize(L.direction.xyz));
                atten *= smoothstep(L.attenuation.w, L.attenuation.z, c);
            }
            // Beyond the range or outside the cone: nothing to add (and no shadow lookups).
            if (atten <= 0.0) continue;
        }
        float intensity = L.direction.w;
#ifdef WITH_SHADOWS
        if (float(i) == shadow.s.camera_offset.w) intensity *= shadow_visibility(pos, n, p);
        if (kind == LIGHT_SPOT) intensity *= spot_visibility(i, pos, n, length(L.position.xyz - pos), p);
#endif
        if (pbr) {
            // Radiance scaled by PI so a white Lambertian surface gets albedo * n.l, the same
            // as the Blinn-Phong diffuse term (lights keep their meaning across modes).
            color += atten * (L.ambient.rgb * amb_response * ao
                              + intensity * PI * L.diffuse.rgb * pbr_direct(n, v, l, albedo, metallic, roughness));
            continue;
        }
        float ndl = max(dot(n, l), 0.0);
        float s = 0.0;
        if (ndl > 0.0) {
            s = phong ? pow(max(dot(reflect(-l, n), v), 0.0), shininess)
                      : pow(max(dot(n, normalize(l + v)), 0.0), shininess);
        }
        color += atten * (L.ambient.rgb * albedo * ao
                          + intensity * (L.diffuse.rgb * albedo * ndl + L.specular.rgb * spec_intensity * s));
    }
    color += texelFetch(emissive_tex, p, 0).rgb;
#ifdef WITH_GI
    color += gi_indirect;
    // GI xray (DebugChannel::Gi = 32): the indirect light only.
    if (frame.f.counts.z == 32u) {
        imageStore(hdr_out, p, vec4(finite_or_zero(gi_indirect), 1.0));
        return;
    }
#else
    // GI xrays without GI: no indirect light, no radiance volume.
    if (frame.f.counts.z == 32u || frame.f.counts.z == 33u) color = vec3(0.0);
#endif
    // Rim light (the original's multiplier / start / end on 1 - n.v).
    if (frame.f.fog_rim.y > 0.0) {
        float rim = smoothstep(frame.f.fog_rim.z, frame.f.fog_rim.w, 1.0 - max(dot(n, v), 0.0));
        color += rim * frame.f.fog_rim.y * albedo;
    }
    // Distance fog: 1 - exp(-(density * distance)^exponent).
    if (frame.f.fog.w > 0.0) {
        float f = 1.0 - exp(-pow(frame.f.fog.w * length(pos), frame.f.fog_rim.x));
        color = mix(color, frame.f.fog.rgb, clamp(f, 0.0, 1.0));
    }
#ifdef WITH_SHADOWS
    // Cascades xray (DebugChannel::Cascades = 31): tint by the cascade that shaded the pixel.
    if (frame.f.counts.z == 31u && g_cascade >= 0) {
        const vec3 tint[4] = vec3[4](vec3(1.0, 0.25, 0.25), vec3(0.25, 1.0, 0.25), vec3(0.3, 0.4, 1.0), vec3(1.0, 1.0, 0.2));
        color = mix(color, tint[g_cascade] * max(luminance(color), 0.2) * 2.0, 0.6);
    }
#endif
    imageStore(hdr_out, p, vec4(finite_or_zero(color), 1.0));
}

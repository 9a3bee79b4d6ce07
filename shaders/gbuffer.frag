#version 460
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "gbuffer.glsl"

layout(set = 0, binding = 0) uniform FrameBlock { FrameConstants f; } frame;
layout(set = 0, binding = 2, std430) readonly buffer MaterialBlock { GpuMaterial m[]; } materials;
layout(set = 1, binding = 0) uniform sampler2D base_color_map;
layout(set = 1, binding = 1) uniform sampler2D normal_map;
layout(set = 1, binding = 2) uniform sampler2D metallic_roughness_map;
layout(set = 1, binding = 3) uniform sampler2D specular_map;
layout(set = 1, binding = 4) uniform sampler2D emissive_map;
layout(set = 1, binding = 5) uniform sampler2D occlusion_map;
layout(set = 1, binding = 6) uniform sampler2D height_map;
layout(push_constant) uniform PushBlock { DrawPush p; } push;

layout(location = 0) in vec3 v_position;
layout(location = 1) in vec3 v_normal;
layout(location = 2) in vec4 v_tangent;
layout(location = 3) in vec2 v_uv;
layout(location = 4) in vec3 v_prev_position;

layout(location = 0) out vec2 o_normal;
layout(location = 1) out vec4 o_albedo;
layout(location = 2) out vec4 o_material;
layout(location = 3) out vec4 o_emissive;
// xyz: the surface's own motion since the previous frame (previous minus current position,
// camera-relative; zero for a still object), which TAA adds before reprojecting.
layout(location = 4) out vec4 o_motion;

// 4x4 ordered dither threshold (Bayer), for alpha BLEND drawn as screen-door transparency.
float bayer4(ivec2 p) {
    const float m[16] = float[16](0, 8, 2, 10, 12, 4, 14, 6, 3, 11, 1, 9, 15, 7, 13, 5);
    return (m[(p.y & 3) * 4 + (p.x & 3)] + 0.5) / 16.0;
}

// Depth below the surface (0 top .. 1 deepest) from the height map (white = high), bilinear
// from the top mip level with repeat wrapping, by hand: inside the march the uv differs
// wildly between neighbouring pixels, and a sampler's footprint estimate (anisotropic
// filtering) must not see that.
ivec2 wrap_texel(ivec2 i, ivec2 size) {
    // Floor-modulo (GLSL's % is undefined for negative operands).
    return i - size * ivec2(floor(vec2(i) / vec2(size)));
}

float depth_at(vec2 uv, vec2 gx, vec2 gy) {
    ivec2 size = textureSize(height_map, 0);
    vec2 t = uv * vec2(size) - 0.5;
    vec2 f = fract(t);
    ivec2 i0 = ivec2(floor(t));
    float h00 = texelFetch(height_map, wrap_texel(i0, size), 0).r;
    float h10 = texelFetch(height_map, wrap_texel(i0 + ivec2(1, 0), size), 0).r;
    float h01 = texelFetch(height_map, wrap_texel(i0 + ivec2(0, 1), size), 0).r;
    float h11 = texelFetch(height_map, wrap_texel(i0 + ivec2(1, 1), size), 0).r;
    return 1.0 - mix(mix(h00, h10, f.x), mix(h01, h11, f.x), f.y);
}

// Steep parallax mapping with parallax-occlusion interpolation (Tatarchuk 2006, "Dynamic
// Parallax Occlusion Mapping with Approximate Soft Shadows") and an optional binary-search
// refinement as in relief mapping (Policarpo et al. 2005): march the view ray through the
// height field in layers (more at grazing angles), then locate the hit between the last two
// layers. `vt`: unit direction to the viewer in the (du, dv, n) frame; returns the shifted uv.
vec2 parallax_uv(vec2 uv, vec3 vt, float scale, vec2 gx, vec2 gy) {
    float layers = mix(push.p.parallax.z, push.p.parallax.y, clamp(vt.z, 0.0, 1.0));
    float step_depth = 1.0 / layers;
    // uv shift per unit of depth; clamped at grazing angles so it stays finite.
    vec2 per_depth = vt.xy / max(vt.z, 0.08) * scale;
    vec2 duv = per_depth * step_depth;
    float d = 0.0;
    float map = depth_at(uv, gx, gy);
    vec2 cur = uv;
    for (int i = 0; i < 256 && d < map && float(i) < layers; ++i) {
        cur -= duv;
        d += step_depth;
        map = depth_at(cur, gx, gy);
    }
    if (d == 0.0) return uv;
    // The hit lies between the previous layer (above the surface) and this one (below).
    vec2 a_uv = cur + duv;
    float a_d = d - step_depth;
    vec2 b_uv = cur;
    float b_d = d;
    for (int k = 0; k < int(push.p.parallax.w); ++k) {
        vec2 m_uv = 0.5 * (a_uv + b_uv);
        float m_d = 0.5 * (a_d + b_d);
        if (m_d < depth_at(m_uv, gx, gy)) { a_uv = m_uv; a_d = m_d; } else { b_uv = m_uv; b_d = m_d; }
    }
    // Secant between the two ends: where the ray depth meets the height field.
    float before = depth_at(a_uv, gx, gy) - a_d;
    float after = depth_at(b_uv, gx, gy) - b_d;
    float w = clamp(before / max(before - after, 1e-6), 0.0, 1.0);
    return mix(a_uv, b_uv, w);
}

// A material map at `uv`. Without parallax: plain implicit-derivative sampling. With it, the
// shifted uv can differ wildly between the pixels of a 2x2 quad, and a footprint estimated
// from those differences (lavapipe's anisotropic filtering does so) averages a large area into
// one pixel; so the level of detail comes from the unshifted uv's gradients, isotropically.
vec4 sample_map(sampler2D s, vec2 uv, bool shifted, vec2 gx, vec2 gy) {
    if (!shifted) return texture(s, uv);
    vec2 size = vec2(textureSize(s, 0));
    float lod = log2(max(max(length(gx * size), length(gy * size)), 1e-8));
    return textureLod(s, uv, lod);
}

void main() {
    GpuMaterial mat = materials.m[push.p.material];
    uint maps = mat.flags.x;
    // Derivatives first, in uniform control flow.
    vec2 gx = dFdx(v_uv), gy = dFdy(v_uv);
    vec3 px = dFdx(v_position), py = dFdy(v_position);
    vec2 uv = v_uv;
    float pscale = push.p.parallax.x * mat.extra.y;
    // Uniform per draw.
    bool shifted = (maps & MAP_HEIGHT) != 0u && pscale > 0.0;
    if (shifted) {
        // The (du, dv) directions on the surface from screen-space derivatives (the cotangent
        // frame, Schuler 2013), so any uv layout and handedness shifts the right way.
        vec3 nn = normalize(v_normal);
        if (!gl_FrontFacing) nn = -nn;
        // Schuler's frame assumes window y up (GL); voxen's projection flips y, so gl_FragCoord
        // y (and dFdy) runs down and the unflipped frame is -grad(u), -grad(v): without the
        // minus the march shifted toward the viewer and showed the height field inverted
        // (found by the reference's exact height-field hit, `reference::parallax`).
        vec3 p2 = cross(py, nn), p1 = cross(nn, px);
        vec3 tu = -(p2 * gx.x + p1 * gy.x);
        vec3 tv = -(p2 * gx.y + p1 * gy.y);
        float lu = length(tu), lv = length(tv);
        if (lu > 1e-20 && lv > 1e-20) {
            vec3 view = normalize(-v_position);
            vec3 vt = vec3(dot(view, tu / lu), dot(view, tv / lv), dot(view, nn));
            if (vt.z > 0.0) uv = parallax_uv(v_uv, vt, pscale, gx, gy);
        }
    }
    vec4 base = mat.base_color;
    if ((maps & MAP_BASE_COLOR) != 0u) base *= sample_map(base_color_map, uv, shifted, gx, gy);
    if (mat.flags.y == ALPHA_MASK && base.a < mat.extra.x) discard;
    if (mat.flags.y == ALPHA_BLEND && base.a < bayer4(ivec2(gl_FragCoord.xy))) discard;

    vec3 n = normalize(v_normal);
    if (!gl_FrontFacing) n = -n;
    if ((maps & MAP_NORMAL) != 0u) {
        vec3 t = v_tangent.xyz - n * dot(n, v_tangent.xyz);
        float tl = length(t);
        if (tl > 1e-6) {
            t /= tl;
            vec3 b = cross(n, t) * (v_tangent.w < 0.0 ? -1.0 : 1.0);
            vec3 tn = sample_map(normal_map, uv, shifted, gx, gy).xyz * 2.0 - 1.0;
            tn.xy *= mat.pbr.z;
            vec3 mapped = mat3(t, b, n) * tn;
            float ml = length(mapped);
            if (ml > 1e-6) n = mapped / ml;
        }
    }

    float metallic = mat.pbr.x;
    float roughness = mat.pbr.y;
    float spec = max(max(mat.specular.r, mat.specular.g), mat.specular.b);
    float shininess = mat.specular.w;
    if ((maps & MAP_METALLIC_ROUGHNESS) != 0u) {
        // glTF: roughness in G, metallic in B. The Blinn-Phong terms follow per pixel, with the
        // same conversion the loader applies to constant materials: F0 = mix(0.04, base, metallic),
        // shininess = 2 / r^4 - 2.
        vec4 mr = sample_map(metallic_roughness_map, uv, shifted, gx, gy);
        roughness *= mr.g;
        metallic *= mr.b;
        vec3 f0 = mix(vec3(0.04), base.rgb, metallic);
        spec = max(max(f0.r, f0.g), f0.b);
        float r = clamp(roughness, 1e-3, 1.0);
        shininess = clamp(2.0 / (r * r * r * r) - 2.0, 1.0, 1024.0);
    }
    if ((maps & MAP_SPECULAR) != 0u) spec *= sample_map(specular_map, uv, shifted, gx, gy).r;
    float ao = 1.0;
    if ((maps & MAP_OCCLUSION) != 0u) ao = mix(1.0, sample_map(occlusion_map, uv, shifted, gx, gy).r, mat.pbr.w);
    vec3 emissive = mat.emissive.rgb;
    if ((maps & MAP_EMISSIVE) != 0u) emissive *= sample_map(emissive_map, uv, shifted, gx, gy).rgb;

    o_normal = encode_normal(n);
    o_albedo = vec4(base.rgb, clamp(spec, 0.0, 1.0));
    o_material = vec4(encode_shininess(shininess), metallic, roughness, ao);
    o_emissive = vec4(finite_or_zero(emissive), 1.0);
    o_motion = vec4(finite_or_zero(v_prev_position - v_position), 0.0);
}

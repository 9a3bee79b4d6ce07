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

layout(location = 0) out vec2 o_normal;
layout(location = 1) out vec4 o_albedo;
layout(location = 2) out vec4 o_material;
layout(location = 3) out vec4 o_emissive;

// 4x4 ordered dither threshold (Bayer), for alpha BLEND drawn as screen-door transparency.
float bayer4(ivec2 p) {
    const float m[16] = float[16](0, 8, 2, 10, 12, 4, 14, 6, 3, 11, 1, 9, 15, 7, 13, 5);
    return (m[(p.y & 3) * 4 + (p.x & 3)] + 0.5) / 16.0;
}

void main() {
    GpuMaterial mat = materials.m[push.p.material];
    uint maps = mat.flags.x;
    vec4 base = mat.base_color;
    if ((maps & MAP_BASE_COLOR) != 0u) base *= texture(base_color_map, v_uv);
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
            vec3 tn = texture(normal_map, v_uv).xyz * 2.0 - 1.0;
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
        vec4 mr = texture(metallic_roughness_map, v_uv);
        roughness *= mr.g;
        metallic *= mr.b;
        vec3 f0 = mix(vec3(0.04), base.rgb, metallic);
        spec = max(max(f0.r, f0.g), f0.b);
        float r = clamp(roughness, 1e-3, 1.0);
        shininess = clamp(2.0 / (r * r * r * r) - 2.0, 1.0, 1024.0);
    }
    if ((maps & MAP_SPECULAR) != 0u) spec *= texture(specular_map, v_uv).r;
    float ao = 1.0;
    if ((maps & MAP_OCCLUSION) != 0u) ao = mix(1.0, texture(occlusion_map, v_uv).r, mat.pbr.w);
    vec3 emissive = mat.emissive.rgb;
    if ((maps & MAP_EMISSIVE) != 0u) emissive *= texture(emissive_map, v_uv).rgb;

    o_normal = encode_normal(n);
    o_albedo = vec4(base.rgb, clamp(spec, 0.0, 1.0));
    o_material = vec4(encode_shininess(shininess), metallic, roughness, ao);
    o_emissive = vec4(finite_or_zero(emissive), 1.0);
}

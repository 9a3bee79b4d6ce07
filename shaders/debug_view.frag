#version 460
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "gbuffer.glsl"
// "Xray": shows one G-buffer channel (or linearised depth / reconstructed position).

layout(set = 0, binding = 0) uniform FrameBlock { FrameConstants f; } frame;
layout(set = 0, binding = 1) uniform sampler2D depth_tex;
layout(set = 0, binding = 2) uniform sampler2D normal_tex;
layout(set = 0, binding = 3) uniform sampler2D albedo_tex;
layout(set = 0, binding = 4) uniform sampler2D material_tex;
layout(set = 0, binding = 5) uniform sampler2D emissive_tex;
layout(push_constant) uniform PushBlock { DebugPush p; } push;
layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 o_color;

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    float depth = texelFetch(depth_tex, p, 0).r;
    vec3 c = vec3(0.0);
    uint mode = push.p.mode.x;
    if (mode == 0u) {
        // Linear view distance from reverse-Z infinite depth: z = near / depth, shown on a log scale.
        float z = depth > 0.0 ? push.p.params.x / depth : 1e30;
        c = vec3(1.0 - clamp(log2(1.0 + z) / log2(1.0 + push.p.params.y), 0.0, 1.0));
    } else if (mode == 1u) {
        c = depth > 0.0 ? decode_normal(texelFetch(normal_tex, p, 0).rg) * 0.5 + 0.5 : vec3(0.0);
    } else if (mode == 2u) {
        c = texelFetch(albedo_tex, p, 0).rgb;
    } else if (mode == 3u) {
        c = vec3(texelFetch(albedo_tex, p, 0).a);
    } else if (mode == 4u) {
        c = vec3(texelFetch(material_tex, p, 0).r);
    } else if (mode == 5u) {
        c = vec3(texelFetch(material_tex, p, 0).g);
    } else if (mode == 6u) {
        c = vec3(texelFetch(material_tex, p, 0).b);
    } else if (mode == 7u) {
        c = vec3(texelFetch(material_tex, p, 0).a);
    } else if (mode == 8u) {
        c = clamp(texelFetch(emissive_tex, p, 0).rgb, 0.0, 1.0);
    } else if (mode == 9u) {
        if (depth > 0.0) {
            vec3 pos = reconstruct_position(frame.f.inv_view_proj, v_uv, depth);
            c = fract(pos / max(push.p.params.y * 0.05, 1e-3));
        }
    }
    o_color = vec4(c, 1.0);
}

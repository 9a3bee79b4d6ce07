#version 460
#extension GL_GOOGLE_include_directive : require
// The meshed terrain's quads into the G-buffer by vertex pulling (no vertex buffers: see
// include/terrain_quad.glsl); firstVertex = 6 x a chunk's face range, firstInstance = its slot.
#include "common.glsl"

layout(set = 0, binding = 0) uniform FrameBlock { FrameConstants f; } frame;
layout(set = 0, binding = 1, std430) readonly buffer QuadBlock { uvec2 q[]; } quads;
layout(set = 0, binding = 2, std430) readonly buffer ChunkBlock { TerrainChunkGpu c[]; } chunks;
layout(set = 0, binding = 3, std430) readonly buffer PaletteBlock { uint k[]; } palette;
layout(push_constant) uniform TerrainDrawBlock { TerrainDrawPush p; } push;

layout(location = 0) flat out vec3 v_normal;
layout(location = 1) flat out vec3 v_albedo;
layout(location = 2) out float v_ao;

#include "terrain_quad.glsl"

vec3 srgb_decode(vec3 c) {
    return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), greaterThan(c, vec3(0.04045)));
}

void main() {
    TerrainVertex v = terrain_vertex(uint(gl_VertexIndex), uint(gl_InstanceIndex), push.p.eye.xyz, push.p.frac.xyz, push.p.frac.w);
    gl_Position = frame.f.view_proj * vec4(v.rel, 1.0);
    v_normal = v.normal;
    v_albedo = srgb_decode(unpackUnorm4x8(palette.k[v.colour]).rgb);
    // eye.w = 1: the LOD debug tint (level 0 unchanged, then red, green, blue, repeating)
    if (push.p.eye.w == 1 && v.level > 0u) {
        const vec3 tints[3] = vec3[3](vec3(1.0, 0.25, 0.2), vec3(0.3, 1.0, 0.3), vec3(0.3, 0.45, 1.0));
        v_albedo = mix(v_albedo, tints[(v.level - 1u) % 3u], 0.6);
    }
    v_ao = v.ao;
}

#version 460
#extension GL_GOOGLE_include_directive : require
// The meshed terrain's quads into the shadow map (depth only, one atlas cell per draw loop), by
// vertex pulling as terrain_draw.vert; positions relative to the shadow map's origin.
#include "common.glsl"

layout(set = 0, binding = 1, std430) readonly buffer QuadBlock { uvec2 q[]; } quads;
layout(set = 0, binding = 2, std430) readonly buffer ChunkBlock { TerrainChunkGpu c[]; } chunks;
layout(push_constant) uniform TerrainShadowBlock { TerrainShadowPush p; } push;

#include "terrain_quad.glsl"

void main() {
    TerrainVertex v = terrain_vertex(uint(gl_VertexIndex), uint(gl_InstanceIndex), push.p.eye.xyz, push.p.frac.xyz, push.p.frac.w);
    gl_Position = push.p.light_view_proj * vec4(v.rel, 1.0);
}

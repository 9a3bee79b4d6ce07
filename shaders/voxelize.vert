#version 460
// GPU voxelizer, vertex stage: the grid's orthographic mapping, world -> grid space
// (grid = (world - origin) / voxel_size, the CPU voxelizer's GridMapping). The geometry stage
// picks one of the three axis-aligned orthographic views per triangle.
#extension GL_GOOGLE_include_directive : require
#include "gpu_types.glsl"

layout(push_constant) uniform PushBlock { VoxelizePush p; } push;

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec2 in_uv;

layout(location = 0) out vec3 v_grid;
layout(location = 1) out vec2 v_uv;

void main() {
    v_grid = (in_position - push.p.origin.xyz) / push.p.voxel_size.xyz;
    v_uv = in_uv;
    gl_Position = vec4(v_grid, 1.0);
}

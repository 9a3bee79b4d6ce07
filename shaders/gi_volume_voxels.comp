#version 460
// A scene's solid colour volume into the GI voxelization (render::gi::volumes): per GI voxel,
// the volume's voxel at its centre (push.to_volume: GI voxel coordinates to the volume's texel
// coordinates, the volume's placement and rotation in it). A solid voxel on the volume's
// surface adds its colour and the outward normal (the occupancy's gradient one GI voxel along
// each axis) to the packed colour and normal volumes with the voxelizer's running average, so
// it meets the meshes' voxels as their triangles meet each other. A solid voxel inside (solid
// on every side) is added black with no normal: opaque to the cones, and nothing to inject.
// Voxels finer than the GI grid are point-sampled at the GI voxel's centre.
#extension GL_GOOGLE_include_directive : require
#include "voxel.glsl"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(set = 0, binding = 0) uniform sampler3D volume_tex;
layout(set = 0, binding = 1, r32ui) uniform coherent volatile uimage3D color_volume;
layout(set = 0, binding = 2, r32ui) uniform coherent volatile uimage3D normal_volume;
layout(push_constant) uniform PushBlock {
    mat4 to_volume;  // GI voxel coordinates -> volume texel coordinates
    uvec4 dims;      // xyz: the GI grid
} push;

float solid(vec3 t) {
    ivec3 i = ivec3(floor(t));
    if (any(lessThan(i, ivec3(0))) || any(greaterThanEqual(i, textureSize(volume_tex, 0)))) return 0.0;
    return texelFetch(volume_tex, i, 0).a > 0.5 ? 1.0 : 0.0;
}

void main() {
    ivec3 v = ivec3(gl_GlobalInvocationID);
    if (any(greaterThanEqual(v, ivec3(push.dims.xyz)))) return;
    vec3 t = (push.to_volume * vec4(vec3(v) + 0.5, 1.0)).xyz;
    ivec3 i = ivec3(floor(t));
    if (any(lessThan(i, ivec3(0))) || any(greaterThanEqual(i, textureSize(volume_tex, 0)))) return;
    vec4 c = texelFetch(volume_tex, i, 0);
    if (c.a <= 0.5) return;
    mat3 axes = mat3(push.to_volume);
    vec3 g = vec3(solid(t + axes[0]) - solid(t - axes[0]), solid(t + axes[1]) - solid(t - axes[1]), solid(t + axes[2]) - solid(t - axes[2]));
    float open = 6.0 - (solid(t + axes[0]) + solid(t - axes[0]) + solid(t + axes[1]) + solid(t - axes[1]) + solid(t + axes[2]) + solid(t - axes[2]));
    vec3 n = length(g) > 0.0 ? -normalize(g) : vec3(0.0);
    vec3 albedo = open > 0.0 ? clamp(c.rgb, 0.0, 1.0) : vec3(0.0);
    VOXEL_ATOMIC_AVG(color_volume, v, albedo);
    VOXEL_ATOMIC_AVG(normal_volume, v, n * 0.5 + 0.5);
}

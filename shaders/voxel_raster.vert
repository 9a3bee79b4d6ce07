#version 460
#extension GL_GOOGLE_include_directive : require
// One point per voxel with a visible face (from voxel_faces.comp); the geometry shader expands it.
#include "common.glsl"
#define VOLUME_NO_PAGES
#include "volume.glsl"

layout(set = 0, binding = 1, std430) readonly buffer FaceBlock { uvec2 f[]; } faces;
layout(location = 0) flat out uvec2 v_voxel;

void main() {
    v_voxel = uint(gl_VertexIndex) < uint(push.v.params.z) ? faces.f[gl_VertexIndex] : uvec2(0u);
    // A list of region-relative positions (streamed terrain: one list per chunk) is drawn with
    // the region's corner, packed 10:10:10 like the positions, as firstInstance (0 otherwise).
    v_voxel.x += uint(gl_InstanceIndex);
    gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
}

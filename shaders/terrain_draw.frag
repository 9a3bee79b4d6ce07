#version 460
#extension GL_GOOGLE_include_directive : require
// Meshed terrain quads into the G-buffer, with the voxel material of volume.glsl's
// write_voxel_gbuffer (diffuse, shininess 16, roughness 0.8, no metal) and the baked AO as the
// occlusion channel (1 for quads meshed without AO).
#include "common.glsl"
#include "gbuffer.glsl"

layout(location = 0) flat in vec3 v_normal;
layout(location = 1) flat in vec3 v_albedo;
layout(location = 2) in float v_ao;
layout(location = 0) out vec2 o_normal;
layout(location = 1) out vec4 o_albedo;
layout(location = 2) out vec4 o_material;
layout(location = 3) out vec4 o_emissive;
// Still in the world: no motion of their own (TAA reprojects them with the camera).
layout(location = 4) out vec4 o_motion;

void main() {
    o_normal = encode_normal(v_normal);
    o_albedo = vec4(clamp(v_albedo, 0.0, 1.0), 0.1);
    o_material = vec4(encode_shininess(16.0), 0.0, 0.8, v_ao);
    o_emissive = vec4(0.0, 0.0, 0.0, 1.0);
    o_motion = vec4(0.0);
}

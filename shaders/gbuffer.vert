#version 460
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(set = 0, binding = 0) uniform FrameBlock { FrameConstants f; } frame;
layout(set = 0, binding = 1, std430) readonly buffer InstanceBlock { GpuInstance i[]; } instances;
layout(push_constant) uniform PushBlock { DrawPush p; } push;

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;
layout(location = 3) in vec4 in_tangent;

layout(location = 0) out vec3 v_position;
layout(location = 1) out vec3 v_normal;
layout(location = 2) out vec4 v_tangent;
layout(location = 3) out vec2 v_uv;
// Where this vertex was in the previous frame, relative to this frame's eye (TAA motion).
layout(location = 4) out vec3 v_prev_position;

void main() {
    GpuInstance inst = instances.i[push.p.instance];
    vec4 world = inst.model * vec4(in_position, 1.0);   // camera-relative
    v_position = world.xyz;
    v_normal = mat3(inst.normal) * in_normal;
    v_tangent = vec4(mat3(inst.model) * in_tangent.xyz, in_tangent.w);
    v_uv = in_uv;
    v_prev_position = (inst.prev_model * vec4(in_position, 1.0)).xyz;
    gl_Position = frame.f.view_proj * world;
}

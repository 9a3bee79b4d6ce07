#version 460
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
// Depth-only shadow map of the main directional light (orthographic, depth 0 near .. 1 far).

layout(set = 0, binding = 0, std430) readonly buffer InstanceBlock { GpuInstance i[]; } instances;
layout(push_constant) uniform PushBlock { ShadowPush p; } push;
layout(location = 0) in vec3 in_position;

void main() {
    gl_Position = push.p.light_view_proj * (instances.i[push.p.instance].model * vec4(in_position, 1.0));
}

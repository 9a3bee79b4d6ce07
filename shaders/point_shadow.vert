#version 460
#extension GL_GOOGLE_include_directive : require
// Point clouds into the shadow map: six vertices per point, a disc of the splat's diameter
// facing the light (the quad is offset in clip space by the radius times the length of the light
// matrix's x / y rows: exact for the orthographic sun cells, first order for spot cells), depth
// only, positions relative to the shadow map's origin (push origin).
#include "common.glsl"

layout(set = 0, binding = 1, std430) readonly buffer PointBlock { GpuPoint p[]; } points;
layout(push_constant) uniform PointShadowPushBlock { PointShadowPush s; } push;
layout(location = 0) out vec2 v_corner;

const vec2 CORNERS[6] = vec2[](vec2(-1.0, -1.0), vec2(1.0, -1.0), vec2(1.0, 1.0), vec2(-1.0, -1.0), vec2(1.0, 1.0), vec2(-1.0, 1.0));

void main() {
    uint count = push.s.params.x;
    uint id = min(uint(gl_VertexIndex) / 6u, max(count, 1u) - 1u);
    vec2 c = CORNERS[gl_VertexIndex % 6];
    mat4 m = push.s.light_view_proj;
    vec4 clip = m * vec4(push.s.origin.xyz + points.p[id].position, 1.0);
    float r = 0.5 * push.s.origin.w;
    vec2 scale = vec2(length(vec3(m[0][0], m[1][0], m[2][0])), length(vec3(m[0][1], m[1][1], m[2][1])));
    v_corner = c;
    gl_Position = clip + vec4(c * r * scale, 0.0, 0.0);
}

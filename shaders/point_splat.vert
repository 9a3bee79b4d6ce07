#version 460
#extension GL_GOOGLE_include_directive : require
// Point clouds into the G-buffer: six vertices (two triangles) per point, no vertex buffer; the
// quad faces the camera and is `size` pixels (POINT_SCREEN) or world units (POINT_WORLD)
// across. point_splat.frag cuts it to a disc and gives it a sphere's depth and normal.
#include "common.glsl"

layout(set = 0, binding = 0) uniform FrameBlock { FrameConstants f; } frame;
layout(set = 0, binding = 1, std430) readonly buffer PointBlock { GpuPoint p[]; } points;
layout(push_constant) uniform PushBlock { PointPush p; } push;

layout(location = 0) out vec2 v_corner;
layout(location = 1) flat out vec3 v_center;
layout(location = 2) flat out float v_radius;
layout(location = 3) flat out vec3 v_albedo;
layout(location = 4) flat out vec4 v_normal;

const vec2 CORNERS[6] = vec2[](vec2(-1.0, -1.0), vec2(1.0, -1.0), vec2(1.0, 1.0), vec2(-1.0, -1.0), vec2(1.0, 1.0), vec2(-1.0, 1.0));

vec3 srgb_to_linear(vec3 c) {
    return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), greaterThan(c, vec3(0.04045)));
}

void main() {
    uint count = push.p.params.y;
    uint id = min(uint(gl_VertexIndex) / 6u, max(count, 1u) - 1u);
    vec2 c = CORNERS[gl_VertexIndex % 6];
    GpuPoint pt = points.p[id];
    vec3 center = push.p.origin.xyz + pt.position;   // camera-relative
    mat4 v = frame.f.view;
    vec3 right = vec3(v[0][0], v[1][0], v[2][0]);
    vec3 up = vec3(v[0][1], v[1][1], v[2][1]);
    float depth = max(-(v * vec4(center, 1.0)).z, 1e-6);
    // a half-width r at view depth d covers r * P11 / d of NDC, i.e. r * P11 / d * H / 2 pixels
    float r = push.p.params.x == POINT_SCREEN
        ? push.p.origin.w * depth / (frame.f.viewport.y * push.p.proj.y)
        : 0.5 * push.p.origin.w;
    v_corner = c;
    v_center = center;
    v_radius = r;
    v_albedo = srgb_to_linear(unpackUnorm4x8(pt.color).rgb);
    v_normal = pt.normal;
    gl_Position = frame.f.view_proj * vec4(center + (right * c.x + up * c.y) * r, 1.0);
}

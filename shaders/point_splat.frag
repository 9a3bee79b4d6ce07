#version 460
#extension GL_GOOGLE_include_directive : require
// Splat fragments: the quad cut to a disc, with the depth and normal of the sphere of the same
// radius (a sphere impostor), so splats intersect meshes and each other correctly and are lit
// and shadowed like meshes. A point's own normal (PLY nx ny nz, or estimated from its neighbours
// on load) shades it when it has one.
#include "common.glsl"
#include "gbuffer.glsl"

layout(set = 0, binding = 0) uniform FrameBlock { FrameConstants f; } frame;

layout(location = 0) in vec2 v_corner;
layout(location = 1) flat in vec3 v_center;
layout(location = 2) flat in float v_radius;
layout(location = 3) flat in vec3 v_albedo;
layout(location = 4) flat in vec4 v_normal;

layout(location = 0) out vec2 o_normal;
layout(location = 1) out vec4 o_albedo;
layout(location = 2) out vec4 o_material;
layout(location = 3) out vec4 o_emissive;
// Still in the world: no motion of their own (TAA reprojects them with the camera).
layout(location = 4) out vec4 o_motion;
layout(depth_greater) out float gl_FragDepth;

void main() {
    float d2 = dot(v_corner, v_corner);
    if (d2 > 1.0) discard;
    mat4 v = frame.f.view;
    vec3 right = vec3(v[0][0], v[1][0], v[2][0]);
    vec3 up = vec3(v[0][1], v[1][1], v[2][1]);
    vec3 back = vec3(v[0][2], v[1][2], v[2][2]);   // towards the camera
    vec3 sphere = right * v_corner.x + up * v_corner.y + back * sqrt(1.0 - d2);
    vec4 clip = frame.f.view_proj * vec4(v_center + sphere * v_radius, 1.0);
    gl_FragDepth = clip.z / clip.w;   // reverse-Z: the sphere's front is nearer (greater)
    vec3 n = sphere;
    if (v_normal.w > 0.5) {
        n = dot(v_normal.xyz, back) < 0.0 ? -v_normal.xyz : v_normal.xyz;
    }
    o_normal = encode_normal(normalize(n));
    o_albedo = vec4(clamp(v_albedo, 0.0, 1.0), 0.1);
    o_material = vec4(encode_shininess(16.0), 0.0, 0.8, 1.0);
    o_emissive = vec4(0.0, 0.0, 0.0, 1.0);
    o_motion = vec4(0.0);
}

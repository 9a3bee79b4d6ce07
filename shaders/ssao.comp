#version 460
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "gbuffer.glsl"
// SSAO (Crytek-style hemisphere variant, as the original engine): samples of a normal-oriented
// hemisphere kernel, denser near the centre, rotated by a tiled 4x4 pattern, compared against
// the depth buffer with a range check. Output: ambient visibility^strength.

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform FrameBlock { FrameConstants f; } frame;
layout(set = 0, binding = 1) uniform SsaoBlock { SsaoConstants s; } ssao;
layout(set = 0, binding = 2) uniform sampler2D depth_tex;
layout(set = 0, binding = 3) uniform sampler2D normal_tex;
layout(set = 0, binding = 4, r32f) uniform writeonly image2D ao_out;

// 4x4 tile of rotation vectors in the tangent plane (the original's small noise texture).
const vec2 ROTATIONS[16] = vec2[16](
    vec2(0.924, 0.383), vec2(-0.383, 0.924), vec2(0.707, -0.707), vec2(-0.981, 0.195),
    vec2(0.195, 0.981), vec2(-0.831, -0.556), vec2(0.556, -0.831), vec2(0.0, 1.0),
    vec2(-0.924, 0.383), vec2(0.383, 0.924), vec2(-0.707, -0.707), vec2(0.981, 0.195),
    vec2(-0.195, 0.981), vec2(0.831, -0.556), vec2(-0.556, -0.831), vec2(1.0, 0.0));

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(ao_out);
    if (p.x >= size.x || p.y >= size.y) return;
    vec2 uv = (vec2(p) + 0.5) / vec2(size);
    float depth = textureLod(depth_tex, uv, 0.0).r;
    if (depth <= 0.0) {
        imageStore(ao_out, p, vec4(1.0));
        return;
    }
    float near = frame.f.camera.x;
    vec3 pos = reconstruct_position(frame.f.inv_view_proj, uv, depth);
    vec3 n = decode_normal(textureLod(normal_tex, uv, 0.0).rg);
    vec2 r2 = ROTATIONS[(p.y & 3) * 4 + (p.x & 3)];
    vec3 rnd = normalize(vec3(r2, 0.3));
    vec3 t = rnd - n * dot(rnd, n);
    t = length(t) > 1e-4 ? normalize(t) : normalize(abs(n.x) < 0.9 ? cross(n, vec3(1, 0, 0)) : cross(n, vec3(0, 1, 0)));
    mat3 tbn = mat3(t, cross(n, t), n);
    float radius = ssao.s.params.x;
    float bias = ssao.s.params.y;
    int count = clamp(int(ssao.s.params.w), 1, 32);
    float pixel_z = near / depth;
    float occlusion = 0.0;
    for (int i = 0; i < count; ++i) {
        vec3 sp = pos + tbn * ssao.s.kernel[i].xyz * radius;
        vec4 clip = frame.f.view_proj * vec4(sp, 1.0);
        if (clip.w <= 1e-5) continue;
        vec2 suv = clip.xy / clip.w * 0.5 + 0.5;
        if (any(lessThan(suv, vec2(0.0))) || any(greaterThan(suv, vec2(1.0)))) continue;
        float d = textureLod(depth_tex, suv, 0.0).r;
        float scene_z = d > 0.0 ? near / d : 1e30;
        float range = smoothstep(0.0, 1.0, radius / max(abs(pixel_z - scene_z), 1e-4));
        occlusion += (scene_z <= clip.w - bias ? 1.0 : 0.0) * range;
    }
    float ao = clamp(1.0 - occlusion / float(count), 0.0, 1.0);
    imageStore(ao_out, p, vec4(pow(ao, ssao.s.params.z)));
}

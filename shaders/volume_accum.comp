#version 460
#extension GL_GOOGLE_include_directive : require
// Accumulate mode for scalar volumes: front-to-back compositing through the transfer function
// onto the lit HDR image, stopping at the G-buffer depth (meshes and first-hit voxels) and at
// opacity 0.99; empty bricks / coarse cells are skipped.
#include "common.glsl"
#include "volume.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform FrameBlock { FrameConstants f; } frame;
layout(set = 0, binding = 1) uniform sampler2D depth_tex;
layout(set = 0, binding = 2, rgba16f) uniform image2D hdr;

void main() {
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (px.x >= int(frame.f.viewport.x) || px.y >= int(frame.f.viewport.y)) return;
    vec2 uv = (vec2(px) + 0.5) * frame.f.viewport.zw;
    vec3 dir = pixel_ray(frame.f.inv_view_proj, uv);
    vec3 vs = push.v.voxel_size.xyz;
    vec3 o = -push.v.origin.xyz / vs;
    vec3 d = dir / vs;
    ivec3 dims = ivec3(push.v.dims.xyz);
    float t0, t1;
    int axis;
    if (!volume_interval(o, d, vec3(dims), t0, t1, axis)) return;
    float depth = texelFetch(depth_tex, px, 0).r;
    if (depth > 0.0) {
        vec3 p = reconstruct_position(frame.f.inv_view_proj, uv, depth);
        t1 = min(t1, dot(p, dir) / dot(dir, dir));
    }
    float step_vox = max(push.v.params.y, 0.01);
    float dt = step_vox / max(length(d), 1e-20);
    float empty = push.v.tf_lo.a;
    vec3 c = vec3(0.0);
    float a = 0.0;
    float t = t0;
    int max_steps = int(push.v.params.z) * 4;
    for (int i = 0; i < max_steps && t < t1; ++i) {
        vec3 p = o + d * t;
        ivec3 v = clamp(ivec3(floor(p)), ivec3(0), dims - 1);
        int s = skip_size(v, empty + 1e-6);
        if (s > 1) {
            int ax;
            t = max(exit_cell(o, d, v, s, ax), t) + dt * 1e-3;
            continue;
        }
        vec4 tf = transfer(texture(volume_tex, p / vec3(dims)).r);
        // Opacity per voxel of travel, corrected for the step length.
        float alpha = 1.0 - pow(1.0 - clamp(tf.a, 0.0, 0.999), step_vox);
        c += (1.0 - a) * alpha * tf.rgb;
        a += (1.0 - a) * alpha;
        if (a > 0.99) break;
        t += dt;
    }
    vec4 bg = imageLoad(hdr, px);
    imageStore(hdr, px, vec4(finite_or_zero(c + (1.0 - a) * bg.rgb), bg.a));
}

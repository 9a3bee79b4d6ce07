#version 460
#extension GL_GOOGLE_include_directive : require
// First-hit ray march of one voxel volume into the G-buffer (after the meshes): the depth test
// against gl_FragDepth keeps whichever of mesh and voxel is nearer.
#include "common.glsl"
#define VOLUME_GBUFFER_OUT
#include "volume.glsl"

layout(set = 0, binding = 0) uniform FrameBlock { FrameConstants f; } frame;

// Drawn either as the full-screen triangle or as the back faces of the volume's box
// (volume_march.vert): the ray comes from the pixel position in both cases.
void main() {
    vec2 uv = gl_FragCoord.xy * frame.f.viewport.zw;
    vec3 dir = pixel_ray(frame.f.inv_view_proj, uv);
    vec3 vs = push.v.voxel_size.xyz;
    vec3 o, d;
    volume_ray(dir, o, d);
    ivec3 dims = ivec3(push.v.dims.xyz);
    float t0, t1;
    int axis0;
    // Scalar volumes are clipped (box and plane, see clipped_interval); the clip box of other
    // volumes is the whole box.
    if (!clipped_interval(o, d, vec3(dims), t0, t1, axis0)) discard;
    float t;
    ivec3 cell;
    int axis;
    if (!march_first(o, d, t0, t1, axis0, solid_threshold(), int(push.v.params.z), t, cell, axis)) discard;
    vec3 n = -normalize(dir);
    bool cut = false;
    if (axis >= 0) {
        n = entry_normal(d, axis, vec3(dims), vs);
        // Entered through a clip face (not the volume's own boundary): the cut stays flat.
        cut = axis == 3 || (t > t0 - 1e-5 && t < t0 + 1e-5 && (volume_clip_lo(push.v)[axis] > 0.0 || volume_clip_hi(push.v)[axis] < 1.0));
    }
    vec3 albedo;
    if (volume_is_scalar()) {
        // Gradient of the scalar field (central differences), pointing out of the solid.
        ivec3 ex = ivec3(1, 0, 0), ey = ivec3(0, 1, 0), ez = ivec3(0, 0, 1);
        ivec3 hi = dims - 1;
        vec3 g = vec3(
            voxel_value(clamp(cell + ex, ivec3(0), hi)) - voxel_value(clamp(cell - ex, ivec3(0), hi)),
            voxel_value(clamp(cell + ey, ivec3(0), hi)) - voxel_value(clamp(cell - ey, ivec3(0), hi)),
            voxel_value(clamp(cell + ez, ivec3(0), hi)) - voxel_value(clamp(cell - ez, ivec3(0), hi))) / vs;
        if (length(g) > 1e-6 && !cut) n = -normalize(volume_to_world(g));
        albedo = scalar_albedo();
    } else {
        albedo = texelFetch(volume_tex, cell, 0).rgb;
    }
    vec4 clip = frame.f.view_proj * vec4(dir * t, 1.0);
    gl_FragDepth = clamp(clip.z / clip.w, 0.0, 1.0);
    write_voxel_gbuffer(n, albedo);
}

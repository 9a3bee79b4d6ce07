#version 460
#extension GL_GOOGLE_include_directive : require
// Projections of scalar volumes onto the lit HDR image (after lighting and sky), per the mode in
// push dims.w: composite (front-to-back through the transfer function, optionally shaded by the
// gradient and the main directional light, optionally pre-integrated: WITH_PREINTEGRATION),
// maximum / minimum intensity projection, or the mean value. Rays stop at the G-buffer depth
// (meshes and first-hit voxels), at the clip box / plane, and (composite) at opacity 0.99;
// bricks / coarse cells below the transparent threshold are skipped.
#include "common.glsl"
#include "volume.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform FrameBlock { FrameConstants f; } frame;
layout(set = 0, binding = 1) uniform sampler2D depth_tex;
layout(set = 0, binding = 2, rgba16f) uniform image2D hdr;
layout(set = 0, binding = 3, std430) readonly buffer LightBlock { GpuLight l[]; } lights;
// The transfer function: N x 1 linear RGB + opacity per voxel over the TF coordinate 0..1.
layout(set = 0, binding = 4) uniform sampler2D tf_tex;
#ifdef WITH_PREINTEGRATION
// Pre-integrated segments: (s_front, s_back) -> premultiplied colour and alpha of one step.
layout(set = 0, binding = 5) uniform sampler2D preint_tex;
#endif

// TF coordinate (0..1) of a data value through the window (window_axes.xy).
float tf_coord(float x) {
    float lo = push.v.window_axes.x;
    float hi = max(push.v.window_axes.y, lo + 1e-6);
    return clamp((x - lo) / (hi - lo), 0.0, 1.0);
}

// Texture coordinate of TF coordinate u in a table of n texels (texel centres at the ends).
float texel_coord(float u, float n) { return (u * (n - 1.0) + 0.5) / n; }

vec4 transfer(float x) {
    float n = float(textureSize(tf_tex, 0).x);
    return texture(tf_tex, vec2(texel_coord(tf_coord(x), n), 0.5));
}

float sample_volume(vec3 p, vec3 dims) { return volume_is_bricked() ? bricked_sample(p) : texture(volume_tex, p / dims).r; }

// Gradient of the scalar field at p (central differences of the filtered texture, one voxel
// apart), per voxel.
vec3 gradient(vec3 p, vec3 dims) {
    vec3 g;
    for (int k = 0; k < 3; ++k) {
        vec3 e = vec3(0.0);
        e[k] = 1.0;
        g[k] = sample_volume(p + e, dims) - sample_volume(p - e, dims);
    }
    return 0.5 * g;
}

// Blinn-Phong of the TF colour c at p, lit by light li (ambient 0.3, diffuse 0.7, specular 0.3,
// shininess 32; two-sided: the surface faces the viewer). Weak gradients (nearly homogeneous
// regions) stay unshaded.
vec3 shade(vec3 c, vec3 p, vec3 dims, vec3 view_dir, int li) {
    vec3 vs = push.v.voxel_size.xyz;
    vec3 g = gradient(p, dims) / vs;
    float mag = length(g * vs);
    if (li < 0 || mag < 1e-4) return c;
    GpuLight L = lights.l[li];
    vec3 n = -normalize(volume_to_world(g));
    vec3 v = -view_dir;
    if (dot(n, v) < 0.0) n = -n;
    vec3 l = -normalize(L.direction.xyz);
    float intensity = L.direction.w;
    float ndl = max(dot(n, l), 0.0);
    float spec = ndl > 0.0 ? pow(max(dot(n, normalize(l + v)), 0.0), 32.0) : 0.0;
    vec3 lit = c * (0.3 + 0.7 * ndl * intensity * L.diffuse.rgb) + 0.3 * spec * intensity * L.specular.rgb;
    // Blend in by gradient strength (0.02 per voxel is a clear boundary in 0..1 data).
    return mix(c, lit, clamp(mag / 0.02, 0.0, 1.0));
}

void main() {
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (px.x >= int(frame.f.viewport.x) || px.y >= int(frame.f.viewport.y)) return;
    vec2 uv = (vec2(px) + 0.5) * frame.f.viewport.zw;
    vec3 dir = pixel_ray(frame.f.inv_view_proj, uv);
    vec3 o, d;
    volume_ray(dir, o, d);
    ivec3 dims = ivec3(push.v.dims.xyz);
    vec3 fdims = vec3(dims);
    float t0, t1;
    int axis;
    if (!clipped_interval(o, d, fdims, t0, t1, axis)) return;
    float depth = texelFetch(depth_tex, px, 0).r;
    if (depth > 0.0) {
        vec3 p = reconstruct_position(frame.f.inv_view_proj, uv, depth);
        t1 = min(t1, dot(p, dir) / dot(dir, dir));
    }
    if (t1 <= t0) return;
    uint mode = (push.v.dims.w >> VOLUME_MODE_SHIFT) & 15u;
    bool shading = (push.v.dims.w & VOLUME_SHADING) != 0u;
    int light = int(push.v.origin.w);
    vec3 view_dir = normalize(dir);
    float step_vox = max(push.v.params.y, 1e-3);
    float dt = step_vox / max(length(d), 1e-20);
    float opacity = push.v.params.w;
    float empty = push.v.iso_color.a;
    vec3 c = vec3(0.0);
    float a = 0.0;
    float vmax = -1.0, vmin = 2.0, vsum = 0.0;
    int count = 0;
    float t = t0;
    int max_steps = int(push.v.params.z) * 4;
#ifdef WITH_PREINTEGRATION
    float pn = float(textureSize(preint_tex, 0).x);
    float u_prev = -1.0;
#endif
    for (int i = 0; i < max_steps && t < t1; ++i) {
        vec3 p = o + d * t;
        ivec3 v = clamp(ivec3(floor(p)), ivec3(0), dims - 1);
        int s = skip_size(v, empty + 1e-6);
        if (s > 1) {
            int ax;
            t = max(exit_cell(o, d, v, s, ax), t) + dt * 1e-3;
#ifdef WITH_PREINTEGRATION
            u_prev = -1.0;
#endif
            continue;
        }
        float x = sample_volume(p, fdims);
        if (mode == VOLUME_MODE_COMPOSITE) {
#ifdef WITH_PREINTEGRATION
            // One segment from the previous sample to this one (none after a skip).
            float u = tf_coord(x);
            if (u_prev >= 0.0) {
                vec4 seg = texture(preint_tex, vec2(texel_coord(u_prev, pn), texel_coord(u, pn)));
                vec3 sc = seg.rgb;
                if (shading && seg.a > 0.0) sc = shade(seg.rgb / seg.a, p, fdims, view_dir, light) * seg.a;
                c += (1.0 - a) * sc;
                a += (1.0 - a) * seg.a;
            }
            u_prev = u;
#else
            vec4 tf = transfer(x);
            // Opacity per voxel of travel, corrected for the step length.
            float alpha = 1.0 - pow(1.0 - clamp(tf.a * opacity, 0.0, 0.999), step_vox);
            if (alpha > 0.0) {
                vec3 rgb = shading ? shade(tf.rgb, p, fdims, view_dir, light) : tf.rgb;
                c += (1.0 - a) * alpha * rgb;
                a += (1.0 - a) * alpha;
            }
#endif
            if (a > 0.99) break;
        } else {
            vmax = max(vmax, x);
            vmin = min(vmin, x);
            vsum += x;
            count += 1;
            // Nothing can exceed the data range: the projection is settled.
            if ((mode == VOLUME_MODE_MIP && vmax >= 1.0) || (mode == VOLUME_MODE_MINIP && vmin <= 0.0)) break;
        }
        t += dt;
    }
    vec4 bg = imageLoad(hdr, px);
    if (mode != VOLUME_MODE_COMPOSITE) {
        // The projected value through the transfer function: its colour over the background,
        // weighted by its opacity (0..1, the table's own, not per step).
        if (count == 0) return;
        float x = mode == VOLUME_MODE_MIP ? vmax : (mode == VOLUME_MODE_MINIP ? vmin : vsum / float(count));
        vec4 tf = transfer(x);
        a = clamp(tf.a, 0.0, 1.0);
        c = tf.rgb * a;
    }
    imageStore(hdr, px, vec4(finite_or_zero(c + (1.0 - a) * bg.rgb), bg.a));
}

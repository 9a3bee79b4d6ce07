#version 460
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "gbuffer.glsl"
// TAA resolve (Karis 2014, "High-Quality Temporal Supersampling"): the jittered current HDR
// frame blended into a history reprojected through the depth buffer, the surface's own motion
// (the G-buffer's motion target: moving instances) and the camera motion,
// the history clamped to the current 3x3 neighbourhood's variance box in YCoCg (Salvi 2016,
// "An Excursion in Temporal Supersampling") and rejected where the surface it holds is not the
// one seen now (disocclusion: its stored camera distance differs). History alpha = camera
// distance of the pixel (65000 for the sky). An optional unsharp mask on the output only.
// push.p: reproject = previous unjittered view-projection x translation(eye now - eye before);
// jitter.xy = this frame's jitter in uv, jitter.z = clamp on; params = (blend, sharpen, depth tolerance, history ok).

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform FrameBlock { FrameConstants f; } frame;
layout(set = 0, binding = 1) uniform sampler2D depth_tex;
layout(set = 0, binding = 2) uniform sampler2D hdr_tex;
layout(set = 0, binding = 3) uniform sampler2D history_tex;
layout(set = 0, binding = 4, rgba16f) uniform writeonly image2D history_out;
layout(set = 0, binding = 5, rgba16f) uniform writeonly image2D taa_out;
// The G-buffer's per-object motion: xyz = where the surface was last frame minus where it is.
layout(set = 0, binding = 6) uniform sampler2D motion_tex;
layout(push_constant) uniform PushBlock { TaaPush p; } push;

const float SKY_DISTANCE = 65000.0;

vec3 to_ycocg(vec3 c) {
    return vec3(0.25 * c.r + 0.5 * c.g + 0.25 * c.b, 0.5 * c.r - 0.5 * c.b, -0.25 * c.r + 0.5 * c.g - 0.25 * c.b);
}
vec3 from_ycocg(vec3 c) {
    return vec3(c.x + c.y - c.z, c.x + c.z, c.x - c.y - c.z);
}
// HDR values are compressed before blending so one bright texel cannot dominate (Karis 2014).
vec3 tonemap_weight(vec3 c) { return c / (1.0 + luminance(c)); }
vec3 tonemap_unweight(vec3 c) { return c / max(1.0 - luminance(c), 1e-3); }

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(taa_out);
    if (p.x >= size.x || p.y >= size.y) return;
    vec2 uv = (vec2(p) + 0.5) / vec2(size);
    vec3 cur = tonemap_weight(max(finite_or_zero(texelFetch(hdr_tex, p, 0).rgb), vec3(0.0)));
    // Neighbourhood moments in YCoCg.
    vec3 m1 = vec3(0.0), m2 = vec3(0.0), lo = vec3(1e9), hi = vec3(-1e9);
    for (int y = -1; y <= 1; ++y) {
        for (int x = -1; x <= 1; ++x) {
            vec3 c = to_ycocg(tonemap_weight(max(finite_or_zero(texelFetch(hdr_tex, clamp(p + ivec2(x, y), ivec2(0), size - 1), 0).rgb), vec3(0.0))));
            m1 += c;
            m2 += c * c;
            lo = min(lo, c);
            hi = max(hi, c);
        }
    }
    vec3 mean = m1 / 9.0;
    vec3 sigma = sqrt(max(m2 / 9.0 - mean * mean, vec3(0.0)));
    vec3 box_lo = max(lo, mean - 1.25 * sigma);
    vec3 box_hi = min(hi, mean + 1.25 * sigma);

    // Where this pixel's surface was in the last frame.
    float depth = texelFetch(depth_tex, p, 0).r;
    vec4 prev_clip;
    float dist;
    float expected;
    if (depth <= 0.0) {
        // Sky: a direction (w = 0) moves with the rotation only.
        vec4 d = frame.f.inv_view_proj * vec4(uv * 2.0 - 1.0, 0.0, 1.0);
        prev_clip = push.p.reproject * vec4(d.xyz, 0.0);
        dist = SKY_DISTANCE;
        expected = SKY_DISTANCE;
    } else {
        vec3 pos = reconstruct_position(frame.f.inv_view_proj, uv, depth);
        dist = length(pos);
        // The motion of the nearest surface in the 3x3 neighbourhood (Karis 2014): an edge
        // pixel moves with the object in front, so a moving object's anti-aliased edge
        // follows it instead of trailing behind.
        ivec2 mp = p;
        float nearest = depth;
        for (int y = -1; y <= 1; ++y) {
            for (int x = -1; x <= 1; ++x) {
                ivec2 q = clamp(p + ivec2(x, y), ivec2(0), size - 1);
                float d = texelFetch(depth_tex, q, 0).r;
                if (d > nearest) { nearest = d; mp = q; }
            }
        }
        // Where the surface was (a moving object's own motion added), then through the
        // previous camera; its distance relative to the previous eye (reproject's translation).
        vec3 was = pos + finite_or_zero(texelFetch(motion_tex, mp, 0).xyz);
        prev_clip = push.p.reproject * vec4(was, 1.0);
        expected = length(was + push.p.reproject_eye.xyz);
    }
    vec2 prev_uv = prev_clip.xy / max(prev_clip.w, 1e-6) * 0.5 + 0.5 + push.p.jitter.xy;
    float alpha = clamp(push.p.params.x, 0.0, 1.0);
    bool valid = push.p.params.w > 0.5 && prev_clip.w > 0.0 && all(greaterThanEqual(prev_uv, vec2(0.0))) && all(lessThanEqual(prev_uv, vec2(1.0)));
    vec3 result = cur;
    if (valid) {
        vec4 h = textureLod(history_tex, prev_uv, 0.0);
        // The surface seen now was in the history if its distance lies within the range of
        // the 3x3 history texels around the reprojected point (a range, not one filtered
        // value: along a jittered edge either side may have been sampled last frame).
        ivec2 hp = ivec2(prev_uv * vec2(size));
        float dmin = 1e9, dmax = 0.0;
        for (int y = -1; y <= 1; ++y) {
            for (int x = -1; x <= 1; ++x) {
                float a = texelFetch(history_tex, clamp(hp + ivec2(x, y), ivec2(0), size - 1), 0).a;
                dmin = min(dmin, a);
                dmax = max(dmax, a);
            }
        }
        float tol = max(push.p.params.z, 1e-4);
        bool same_surface = expected >= dmin * (1.0 - tol) && expected <= dmax * (1.0 + tol);
        if (same_surface) {
            vec3 hist = push.p.jitter.z > 0.5 ? from_ycocg(clamp(to_ycocg(h.rgb), box_lo, box_hi)) : h.rgb;
            result = mix(hist, cur, alpha);
        }
    }
    imageStore(history_out, p, vec4(result, dist));
    vec3 sharpened = result + push.p.params.y * (result - from_ycocg(mean));
    imageStore(taa_out, p, vec4(finite_or_zero(tonemap_unweight(max(sharpened, vec3(0.0)))), 1.0));
}

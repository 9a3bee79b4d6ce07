#version 460
// GI temporal accumulation (render::passes::gi_trace): this frame's trace (gi_trace.comp:
// rgb irradiance term, a visibility; trace resolution) blended into a graph history resource
// ("gi.history", the same size). Trace pixel q samples G-buffer pixel q * scale; its surface
// point is reprojected into the previous frame with the camera's motion, the history is read
// there (bilinear), clamped to the min/max box of this frame's 3x3 trace neighbourhood (which
// also rejects a disoccluded history: it holds another surface's light) and blended with
// weight `blend` for this frame (an exponential moving average; Karis 2014, "High-Quality
// Temporal Supersampling", here on the indirect term rather than the lit image).
// push.p: reproject = previous unjittered view-projection x translation(eye now - eye before);
// jitter.w = trace scale; params = (blend, -, -, history ok).
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "gbuffer.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform FrameBlock { FrameConstants f; } frame;
layout(set = 0, binding = 1) uniform sampler2D depth_tex;
layout(set = 0, binding = 2) uniform sampler2D trace_tex;
layout(set = 0, binding = 3) uniform sampler2D history_tex;
layout(set = 0, binding = 4, rgba16f) uniform writeonly image2D history_out;
layout(push_constant) uniform PushBlock { TaaPush p; } push;

void main() {
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(history_out);
    if (q.x >= size.x || q.y >= size.y) return;
    vec4 cur = texelFetch(trace_tex, q, 0);
    ivec2 full = textureSize(depth_tex, 0);
    int scale = max(int(push.p.jitter.w), 1);
    ivec2 p = min(q * scale, full - 1);
    float depth = texelFetch(depth_tex, p, 0).r;
    if (depth <= 0.0 || push.p.params.w < 0.5) {
        imageStore(history_out, q, cur);
        return;
    }
    // The box of this frame's neighbours on a surface (the background's zero would widen it).
    vec4 lo = cur, hi = cur;
    for (int y = -1; y <= 1; ++y) {
        for (int x = -1; x <= 1; ++x) {
            ivec2 o = clamp(q + ivec2(x, y), ivec2(0), size - 1);
            if (texelFetch(depth_tex, min(o * scale, full - 1), 0).r <= 0.0) continue;
            vec4 c = texelFetch(trace_tex, o, 0);
            lo = min(lo, c);
            hi = max(hi, c);
        }
    }
    vec2 uv = (vec2(p) + 0.5) / vec2(full);
    vec3 pos = reconstruct_position(frame.f.inv_view_proj, uv, depth);
    vec4 prev_clip = push.p.reproject * vec4(pos, 1.0);
    vec2 prev_uv = prev_clip.xy / max(prev_clip.w, 1e-6) * 0.5 + 0.5;
    vec4 result = cur;
    if (prev_clip.w > 0.0 && all(greaterThanEqual(prev_uv, vec2(0.0))) && all(lessThanEqual(prev_uv, vec2(1.0)))) {
        // G-buffer pixel coordinates to trace texel coordinates: sample q sits at the centre of
        // G-buffer pixel q * scale.
        vec2 hc = (prev_uv * vec2(full) - 0.5) / float(scale) + 0.5;
        vec4 h = clamp(textureLod(history_tex, hc / vec2(size), 0.0), lo, hi);
        result = mix(h, cur, clamp(push.p.params.x, 0.0, 1.0));
    }
    imageStore(history_out, q, vec4(finite_or_zero(result.rgb), clamp(result.a, 0.0, 1.0)));
}

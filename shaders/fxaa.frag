#version 460
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
// FXAA after Timothy Lottes, "FXAA" (NVIDIA white paper, 2009) / FXAA 3.11 quality preset:
// local-contrast edge test on luma, edge orientation, a search along the edge for its ends, and a
// blend across it (plus sub-pixel blending). Works on the tone-mapped image.

layout(set = 0, binding = 0) uniform sampler2D ldr;
layout(push_constant) uniform PushBlock { FxaaPush p; } push;
layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 o_color;

// The target is sRGB: sampling returns linear colour; sqrt approximates perceptual luma.
float luma(vec2 uv) { return sqrt(max(luminance(textureLod(ldr, uv, 0.0).rgb), 0.0)); }

const float STEPS[12] = float[12](1.0, 1.0, 1.0, 1.0, 1.0, 1.5, 2.0, 2.0, 2.0, 2.0, 4.0, 8.0);

void main() {
    vec2 t = push.p.texel.xy;
    vec2 uv = v_uv;
    vec4 center = textureLod(ldr, uv, 0.0);
    float m = sqrt(max(luminance(center.rgb), 0.0));
    float n = luma(uv + vec2(0.0, -t.y));
    float s = luma(uv + vec2(0.0, t.y));
    float e = luma(uv + vec2(t.x, 0.0));
    float w = luma(uv + vec2(-t.x, 0.0));
    float hi = max(max(max(n, s), max(e, w)), m);
    float lo = min(min(min(n, s), min(e, w)), m);
    float range = hi - lo;
    if (range < max(push.p.params.z, hi * push.p.params.y)) {
        o_color = center;
        return;
    }
    if (push.p.params.w > 0.5) {
        o_color = vec4(1.0, 0.0, 0.0, 1.0);
        return;
    }
    float nw = luma(uv + vec2(-t.x, -t.y));
    float ne = luma(uv + vec2(t.x, -t.y));
    float sw = luma(uv + vec2(-t.x, t.y));
    float se = luma(uv + vec2(t.x, t.y));
    // Sub-pixel blend from the 3x3 average.
    float avg = (2.0 * (n + s + e + w) + nw + ne + sw + se) / 12.0;
    float sub = clamp(abs(avg - m) / range, 0.0, 1.0);
    sub = (-2.0 * sub + 3.0) * sub * sub;
    sub = sub * sub * push.p.params.x;
    // Edge orientation.
    float horz = abs(nw + ne - 2.0 * n) + 2.0 * abs(w + e - 2.0 * m) + abs(sw + se - 2.0 * s);
    float vert = abs(nw + sw - 2.0 * w) + 2.0 * abs(n + s - 2.0 * m) + abs(ne + se - 2.0 * e);
    bool horizontal = horz >= vert;
    float l1 = horizontal ? n : w;
    float l2 = horizontal ? s : e;
    float g1 = abs(l1 - m);
    float g2 = abs(l2 - m);
    float step_len = horizontal ? t.y : t.x;
    float pair;
    if (g1 >= g2) {
        step_len = -step_len;
        pair = (l1 + m) * 0.5;
    } else {
        pair = (l2 + m) * 0.5;
    }
    float gradient = max(g1, g2) * 0.25;
    vec2 edge_uv = uv;
    if (horizontal) edge_uv.y += step_len * 0.5; else edge_uv.x += step_len * 0.5;
    vec2 dir = horizontal ? vec2(t.x, 0.0) : vec2(0.0, t.y);
    vec2 uv_n = edge_uv - dir;
    vec2 uv_p = edge_uv + dir;
    float end_n = luma(uv_n) - pair;
    float end_p = luma(uv_p) - pair;
    bool done_n = abs(end_n) >= gradient;
    bool done_p = abs(end_p) >= gradient;
    for (int i = 1; i < 12 && !(done_n && done_p); ++i) {
        if (!done_n) {
            uv_n -= dir * STEPS[i];
            end_n = luma(uv_n) - pair;
            done_n = abs(end_n) >= gradient;
        }
        if (!done_p) {
            uv_p += dir * STEPS[i];
            end_p = luma(uv_p) - pair;
            done_p = abs(end_p) >= gradient;
        }
    }
    float dist_n = horizontal ? uv.x - uv_n.x : uv.y - uv_n.y;
    float dist_p = horizontal ? uv_p.x - uv.x : uv_p.y - uv.y;
    bool nearer_n = dist_n < dist_p;
    float dist = min(dist_n, dist_p);
    float span = max(dist_n + dist_p, 1e-6);
    bool center_below = (m - pair) < 0.0;
    bool good = nearer_n ? ((end_n < 0.0) != center_below) : ((end_p < 0.0) != center_below);
    float offset = good ? 0.5 - dist / span : 0.0;
    float f = max(offset, sub);
    vec2 final_uv = uv;
    if (horizontal) final_uv.y += f * step_len; else final_uv.x += f * step_len;
    o_color = vec4(finite_or_zero(textureLod(ldr, final_uv, 0.0).rgb), 1.0);
}

#version 460
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
// HDR to display: exposure, tone operator, contrast/brightness, gamma. The output target is an
// sRGB format, so the hardware encodes; `gamma` other than 2.2 adjusts before that.

layout(set = 0, binding = 0) uniform sampler2D hdr;
layout(push_constant) uniform PushBlock { TonemapPush p; } push;
layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 o_color;

vec3 uncharted2_curve(vec3 x) {
    // John Hable, "Filmic Tonemapping Operators" (GDC 2010).
    const float A = 0.15, B = 0.50, C = 0.10, D = 0.20, E = 0.02, F = 0.30;
    return ((x * (A * x + C * B) + D * E) / (x * (A * x + B) + D * F)) - E / F;
}

vec3 aces_fitted(vec3 x) {
    // Krzysztof Narkowicz, "ACES Filmic Tone Mapping Curve" (2015).
    return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

void main() {
    vec3 c = finite_or_zero(texture(hdr, v_uv).rgb) * push.p.params.x;
    uint op = push.p.mode.x;
    if (op == 0u) c = c / (1.0 + c);
    else if (op == 1u) c = uncharted2_curve(c * 2.0) / uncharted2_curve(vec3(11.2));
    else if (op == 2u) c = aces_fitted(c);
    c = clamp(c * push.p.params.z + push.p.params.w, 0.0, 1.0);
    c = pow(c, vec3(2.2 / max(push.p.params.y, 0.01)));
    o_color = vec4(c, 1.0);
}

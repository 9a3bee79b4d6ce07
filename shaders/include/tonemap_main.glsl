// Body of the tonemap pass, included by tonemap*.frag with WITH_BLOOM / WITH_AUTO_EXPOSURE
// defined or not (a disabled feature binds nothing). HDR (+ bloom) to display: exposure (manual
// or adapted), tone operator, contrast/brightness, colour-grading LUT, gamma. The output target
// is an sRGB format, so the hardware encodes; `gamma` other than 2.2 adjusts before that.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(set = 0, binding = 0) uniform sampler2D hdr;
// 16x16x16 colour-grading LUT (identity when none is loaded), indexed by sRGB-encoded colour.
layout(set = 0, binding = 1) uniform sampler3D lut;
#ifdef WITH_BLOOM
layout(set = 0, binding = 2) uniform sampler2D bloom_tex;
#endif
#ifdef WITH_AUTO_EXPOSURE
// x: the adapted exposure (written by the exposure passes).
layout(set = 0, binding = 3) uniform sampler2D exposure_tex;
#endif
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

vec3 linear_to_srgb(vec3 c) {
    return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, greaterThan(c, vec3(0.0031308)));
}

vec3 srgb_to_linear(vec3 c) {
    return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), greaterThan(c, vec3(0.04045)));
}

void main() {
    // texelFetch, not a filtered read: a bilinear tap weights neighbours by 0 at the texel
    // centre, but 0 x NaN/Inf is NaN, which would spread one bad texel to its neighbours.
    vec3 c = finite_or_zero(texelFetch(hdr, min(ivec2(gl_FragCoord.xy), textureSize(hdr, 0) - 1), 0).rgb);
#ifdef WITH_BLOOM
    c += finite_or_zero(texture(bloom_tex, v_uv).rgb) * push.p.post.x;
#endif
    float exposure = push.p.params.x;
#ifdef WITH_AUTO_EXPOSURE
    exposure *= texelFetch(exposure_tex, ivec2(0), 0).x;
#endif
    c = max(c, vec3(0.0)) * exposure;
    uint op = push.p.mode.x;
    if (op == 0u) c = c / (1.0 + c);
    else if (op == 1u) c = uncharted2_curve(c * 2.0) / uncharted2_curve(vec3(11.2));
    else if (op == 2u) c = aces_fitted(c);
    c = clamp(c * push.p.params.z + push.p.params.w, 0.0, 1.0);
    if (push.p.mode.y == 1u) {
        // Colour grading as on a display-encoded image: sRGB in, LUT, back to linear.
        vec3 e = clamp(linear_to_srgb(c), 0.0, 1.0);
        c = srgb_to_linear(clamp(textureLod(lut, e * (15.0 / 16.0) + 0.5 / 16.0, 0.0).rgb, 0.0, 1.0));
    }
    float gamma = max(push.p.params.y, 0.01);
    if (push.p.mode.z == 1u) {
        // Pure power curve: encode 1/gamma here, undo the hardware's sRGB encode.
        c = srgb_to_linear(pow(c, vec3(1.0 / gamma)));
    } else {
        c = pow(c, vec3(2.2 / gamma));
    }
    o_color = vec4(c, 1.0);
}

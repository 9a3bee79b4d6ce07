// Body of the sky pass, included by sky*.comp: writes the sky into the HDR image where the
// G-buffer depth is the far plane (reverse-Z: 0). Procedural (gradient from the background
// colour + the main light's sun disc), or from a cubemap (6-layer array, +X -X +Y -Y +Z -Z) or
// an equirectangular image when WITH_CUBEMAP / WITH_EQUIRECT is defined. Not fogged.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform FrameBlock { FrameConstants f; } frame;
layout(set = 0, binding = 1) uniform sampler2D depth_tex;
layout(set = 0, binding = 2, rgba16f) uniform writeonly image2D hdr_out;
#ifdef WITH_CUBEMAP
layout(set = 0, binding = 3) uniform sampler2DArray sky_tex;
#endif
#ifdef WITH_EQUIRECT
layout(set = 0, binding = 3) uniform sampler2D sky_tex;
#endif
layout(push_constant) uniform PushBlock { SkyPush p; } push;

// The same gradient as lighting's background: the background colour towards the zenith,
// paler at the horizon, darker below it.
vec3 gradient(vec3 dir) {
    vec3 bg = frame.f.background.rgb * 2.5;
    vec3 horizon = mix(bg, vec3(2.2), 0.5);
    vec3 ground = bg * 0.3;
    return dir.y >= 0.0 ? mix(horizon, bg, pow(dir.y, 0.6)) : mix(horizon, ground, pow(-dir.y, 0.5));
}

vec3 sky_color(vec3 dir) {
    float a = push.p.params.y;
    vec3 r = vec3(cos(a) * dir.x + sin(a) * dir.z, dir.y, -sin(a) * dir.x + cos(a) * dir.z);
#if defined(WITH_CUBEMAP)
    vec3 m = abs(r);
    float layer;
    vec2 sc;
    if (m.x >= m.y && m.x >= m.z) {
        layer = r.x > 0.0 ? 0.0 : 1.0;
        sc = vec2(r.x > 0.0 ? -r.z : r.z, -r.y) / m.x;
    } else if (m.y >= m.z) {
        layer = r.y > 0.0 ? 2.0 : 3.0;
        sc = vec2(r.x, r.y > 0.0 ? r.z : -r.z) / m.y;
    } else {
        layer = r.z > 0.0 ? 4.0 : 5.0;
        sc = vec2(r.z > 0.0 ? r.x : -r.x, -r.y) / m.z;
    }
    return textureLod(sky_tex, vec3(sc * 0.5 + 0.5, layer), 0.0).rgb * push.p.params.x;
#elif defined(WITH_EQUIRECT)
    vec2 uv = vec2(atan(r.x, -r.z) / (2.0 * PI) + 0.5, acos(clamp(r.y, -1.0, 1.0)) / PI);
    return textureLod(sky_tex, uv, 0.0).rgb * push.p.params.x;
#else
    vec3 c = gradient(dir);
    if (push.p.sun_color.w > 0.5) {
        float d = dot(dir, push.p.sun_dir.xyz);
        float edge = push.p.sun_dir.w;
        // Disc with a soft one-texel-ish rim, plus a halo around it.
        c += push.p.sun_color.rgb * smoothstep(edge - (1.0 - edge) * 0.5, edge, d);
        c += push.p.sun_color.rgb * 0.02 * pow(max(d, 0.0), 256.0);
    }
    return c;
#endif
}

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(hdr_out);
    if (p.x >= size.x || p.y >= size.y) return;
    if (texelFetch(depth_tex, p, 0).r > 0.0) return;
    vec2 uv = (vec2(p) + 0.5) / vec2(size);
    // Reverse-Z infinite far: depth 0 is at infinity; w = 0 gives the view direction.
    vec4 d = frame.f.inv_view_proj * vec4(uv * 2.0 - 1.0, 0.0, 1.0);
    imageStore(hdr_out, p, vec4(clamp(finite_or_zero(sky_color(normalize(d.xyz))), vec3(0.0), vec3(60000.0)), 1.0));
}

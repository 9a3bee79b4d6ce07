// The sky's radiance in a direction (shared by the sky pass and the IBL capture): the
// procedural gradient plus the sun disc (when push.p.sun_color.w > 0.5), or a loaded cubemap /
// equirectangular image (WITH_CUBEMAP / WITH_EQUIRECT). The includer declares `frame`
// (FrameConstants), `push` (SkyPush) and, for a loaded sky, `sky_tex`.
#ifndef SKY_COLOR_GLSL
#define SKY_COLOR_GLSL
#include "cube_coord.glsl"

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
    return textureLod(sky_tex, cube_coord(r), 0.0).rgb * push.p.params.x;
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

#endif

#version 460
#extension GL_GOOGLE_include_directive : require
// Xray of the tiled light culling: lights per 16x16 tile as a heat map (black 0, then blue,
// green, yellow, red at params.x lights; white: overflow, every light is looped over).
#include "common.glsl"
#include "light_tiles.glsl"

layout(set = 0, binding = 0) uniform usampler2D light_tiles;
layout(push_constant) uniform PushBlock { DebugPush p; } push;
layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 o_color;

vec3 heat(float x) {
    const vec3 stops[5] = vec3[5](vec3(0.0), vec3(0.0, 0.2, 1.0), vec3(0.0, 1.0, 0.2), vec3(1.0, 1.0, 0.0), vec3(1.0, 0.0, 0.0));
    float s = clamp(x, 0.0, 1.0) * 4.0;
    int i = min(int(s), 3);
    return mix(stops[i], stops[i + 1], s - float(i));
}

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    ivec2 origin = (p / TILE_SIZE) * TILE_SIZE;
    uint n = texelFetch(light_tiles, origin, 0).r;
    vec3 c = n == TILE_OVERFLOW ? vec3(1.0) : (n == 0u ? vec3(0.0) : heat(float(n) / max(push.p.params.x, 1.0)));
    // Tile grid lines.
    ivec2 q = p - origin;
    if (q.x == 0 || q.y == 0) c *= 0.6;
    o_color = vec4(c, 1.0);
}

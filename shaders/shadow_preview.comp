#version 460
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
// Shadow-map preview, pass 2: tile t of the preview image shows atlas cell t (nearest texel),
// its depth stretched over the cell's range from pass 1: nearest white, farthest dark grey.
// Texels nothing was drawn into (depth 1) are dark blue; tiles past the last cell are black.

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D atlas;
layout(set = 0, binding = 1) uniform sampler2D ranges;
layout(set = 0, binding = 2, rgba8) uniform writeonly image2D preview;
layout(push_constant) uniform PushBlock { ShadowPreviewPush p; } push;

void main() {
    uvec2 p = gl_GlobalInvocationID.xy;
    uint cells = push.p.counts.x;
    uint side = push.p.counts.y;
    uint tile = push.p.counts.z;
    if (p.x >= tile * push.p.counts.w || p.y >= tile) {
        return;
    }
    uint cell = p.x / tile;
    vec4 c = vec4(0.0, 0.0, 0.0, 1.0);
    if (cell < cells) {
        uvec2 q = uvec2(p.x - cell * tile, p.y);
        ivec2 t = ivec2(cell * side + min((q.x * side + side / 2u) / tile, side - 1u), min((q.y * side + side / 2u) / tile, side - 1u));
        float d = texelFetch(atlas, t, 0).r;
        vec2 r = texelFetch(ranges, ivec2(cell, 0), 0).xy;
        if (d >= 1.0) {
            c = vec4(0.08, 0.10, 0.18, 1.0);
        } else {
            float v = r.y > r.x ? clamp((d - r.x) / (r.y - r.x), 0.0, 1.0) : 0.0;
            c = vec4(vec3(1.0 - 0.8 * v), 1.0);
        }
    }
    imageStore(preview, ivec2(p), c);
}

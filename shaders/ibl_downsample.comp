#version 460
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
// One mip of the captured environment cube: the 2x2 box average of the level above (every
// layer), so the prefilter can read a pre-averaged level per sample (filtered importance
// sampling).

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2DArray src_tex;
layout(set = 0, binding = 1, rgba16f) uniform writeonly image2DArray dst_out;

void main() {
    ivec3 p = ivec3(gl_GlobalInvocationID);
    ivec2 size = imageSize(dst_out).xy;
    if (p.x >= size.x || p.y >= size.y || p.z >= 6) return;
    ivec2 s = p.xy * 2;
    vec3 c = texelFetch(src_tex, ivec3(s, p.z), 0).rgb + texelFetch(src_tex, ivec3(s + ivec2(1, 0), p.z), 0).rgb
           + texelFetch(src_tex, ivec3(s + ivec2(0, 1), p.z), 0).rgb + texelFetch(src_tex, ivec3(s + ivec2(1, 1), p.z), 0).rgb;
    imageStore(dst_out, p, vec4(c * 0.25, 1.0));
}

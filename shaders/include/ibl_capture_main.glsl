// Body of the IBL capture pass, included by ibl_capture*.comp: renders the sky (procedural, or
// the loaded cubemap / equirect with WITH_CUBEMAP / WITH_EQUIRECT) into mip 0 of a 6-layer cube
// array. The sun disc is left out (the push has no sun): the sun is the directional light,
// lit analytically, and a sub-degree disc would only be noise in the prefiltered map.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "ibl.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform FrameBlock { FrameConstants f; } frame;
layout(set = 0, binding = 1, rgba16f) uniform writeonly image2DArray cube_out;
#ifdef WITH_CUBEMAP
layout(set = 0, binding = 2) uniform sampler2DArray sky_tex;
#endif
#ifdef WITH_EQUIRECT
layout(set = 0, binding = 2) uniform sampler2D sky_tex;
#endif
layout(push_constant) uniform PushBlock { SkyPush p; } push;

#include "sky_color.glsl"

void main() {
    ivec3 p = ivec3(gl_GlobalInvocationID);
    ivec2 size = imageSize(cube_out).xy;
    if (p.x >= size.x || p.y >= size.y || p.z >= 6) return;
    vec3 d = cube_dir(uint(p.z), (vec2(p.xy) + 0.5) / vec2(size));
    vec3 c = clamp(finite_or_zero(sky_color(d)), vec3(0.0), vec3(60000.0));
    imageStore(cube_out, p, vec4(c, 1.0));
}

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

#include "sky_color.glsl"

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

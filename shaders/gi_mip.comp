#version 460
// One isotropic mip of the GI radiance volume: the mean of the (up to) 2x2x2 texels of the mip
// above (premultiplied rgb averaged), read through a view of that mip. The opacity is the mean
// blended towards the children's maximum by `opacity_max` (settings.gi.opacity_max): a coarse
// texel holding a wall stays nearly opaque, so cones stop at it instead of gathering light
// from its far side (halves the leak into a closed box; see tests/gi.rs).
layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(set = 0, binding = 0) uniform sampler3D src_mip;
layout(set = 0, binding = 1, rgba16f) uniform writeonly image3D dst_mip;
layout(push_constant) uniform PushBlock { vec4 params; } push;  // x: opacity_max

void main() {
    ivec3 p = ivec3(gl_GlobalInvocationID);
    ivec3 size = imageSize(dst_mip);
    if (any(greaterThanEqual(p, size))) return;
    ivec3 src = textureSize(src_mip, 0);
    vec4 sum = vec4(0.0);
    float amax = 0.0;
    for (int k = 0; k < 8; ++k) {
        ivec3 q = min(2 * p + ivec3(k & 1, (k >> 1) & 1, k >> 2), src - 1);
        vec4 t = texelFetch(src_mip, q, 0);
        sum += t;
        amax = max(amax, t.a);
    }
    imageStore(dst_mip, p, vec4(sum.rgb * 0.125, mix(sum.a * 0.125, amax, clamp(push.params.x, 0.0, 1.0))));
}

#version 460
// GI second bounce (render::gi, GiMode::VctTwoBounces): per occupied voxel of the scene
// voxelization, the diffuse cones of include/gi.glsl traced about the voxel's normal through
// the first-bounce volume (direct light x albedo: "gi.direct", with its isotropic mips, or
// under WITH_GI_ANISO the six directional chains built from it), and
// the voxel's outgoing radiance written to mip 0 of the radiance volume the frame's trace
// reads: direct + albedo x gathered x strength. So the pixels' cones gather light that has
// bounced once off the voxels before (two bounces in all). Both sides of a voxel whose
// normals averaged out (a thin surface seen from both sides) gather about +y and -y and keep
// the mean, as the injection lights such a voxel from either side.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "voxel.glsl"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(set = 0, binding = 0, r32ui) uniform readonly uimage3D color_volume;
layout(set = 0, binding = 1, r32ui) uniform readonly uimage3D normal_volume;
layout(set = 0, binding = 2) uniform sampler3D direct_volume;
#ifdef WITH_GI_ANISO
layout(set = 0, binding = 4) uniform sampler3D gi_aniso_px;
layout(set = 0, binding = 5) uniform sampler3D gi_aniso_nx;
layout(set = 0, binding = 6) uniform sampler3D gi_aniso_py;
layout(set = 0, binding = 7) uniform sampler3D gi_aniso_ny;
layout(set = 0, binding = 8) uniform sampler3D gi_aniso_pz;
layout(set = 0, binding = 9) uniform sampler3D gi_aniso_nz;
#endif
#include "gi.glsl"
layout(set = 0, binding = 3, rgba16f) uniform writeonly image3D radiance_out;
// origin = (0, 0, 0, 1): positions are in voxels; bias.z: the GI strength.
layout(push_constant) uniform PushBlock { GiTrace t; } push;

void main() {
    ivec3 v = ivec3(gl_GlobalInvocationID);
    if (any(greaterThanEqual(v, ivec3(push.t.dims.xyz)))) return;
    vec4 direct = texelFetch(direct_volume, v, 0);
    uint c = imageLoad(color_volume, v).r;
    if (c == 0u) {
        imageStore(radiance_out, v, direct);
        return;
    }
    vec3 albedo = avg_value(c);
    vec3 n = avg_value(imageLoad(normal_volume, v).r) * 2.0 - 1.0;
    float nlen = length(n);
    vec3 centre = vec3(v) + 0.5;
    vec3 gathered;
    if (nlen < 0.3) {
        gathered = 0.5 * (gi_diffuse(direct_volume, push.t, centre, vec3(0.0, 1.0, 0.0), 0.0).rgb + gi_diffuse(direct_volume, push.t, centre, vec3(0.0, -1.0, 0.0), 0.0).rgb);
    } else {
        gathered = gi_diffuse(direct_volume, push.t, centre, n / nlen, 0.0).rgb;
    }
    vec3 bounce = albedo * finite_or_zero(gathered) * push.t.bias.z;
    imageStore(radiance_out, v, vec4(direct.rgb + bounce * direct.a, direct.a));
}

#version 460
// GI trace (render::passes::gi_trace): voxel cone tracing (include/gi.glsl) of the diffuse
// cones, the cone-traced visibility and the optional specular cone, once per pixel of the trace
// resolution. At full resolution trace pixel q is G-buffer pixel q; at half resolution it is
// the top-left pixel of the 2x2 block q (push.t.pad.x = 2), and the lighting pass upsamples
// with depth and normal weights. With temporal accumulation (push.t.pad.y = 1) the cone set is
// turned about the normal per pixel and per frame (interleaved gradient noise plus the golden
// ratio sequence), so the history (gi_temporal.comp) averages more directions than one frame
// traces.
// Outputs: diffuse_out rgb = the cosine-weighted mean radiance of the cones (a Lambertian
// surface reflects albedo x rgb), a = visibility (1 = open); specular_out rgb = the specular
// cone's radiance (the lighting pass multiplies by its F0).
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "gbuffer.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform FrameBlock { FrameConstants f; } frame;
layout(set = 0, binding = 1) uniform sampler2D depth_tex;
layout(set = 0, binding = 2) uniform sampler2D normal_tex;
layout(set = 0, binding = 3) uniform sampler2D material_tex;
layout(set = 0, binding = 4) uniform sampler3D gi_volume;
#ifdef WITH_GI_ANISO
layout(set = 0, binding = 5) uniform sampler3D gi_aniso_px;
layout(set = 0, binding = 6) uniform sampler3D gi_aniso_nx;
layout(set = 0, binding = 7) uniform sampler3D gi_aniso_py;
layout(set = 0, binding = 8) uniform sampler3D gi_aniso_ny;
layout(set = 0, binding = 9) uniform sampler3D gi_aniso_pz;
layout(set = 0, binding = 10) uniform sampler3D gi_aniso_nz;
#endif
#ifdef WITH_GI_CLIPMAP
// Mirrors render::gi::clipmap::GiClipConstants.
layout(set = 0, binding = 13) uniform ClipBlock { vec4 corner[6]; } clip;
#endif
#include "gi.glsl"
layout(set = 0, binding = 11, rgba16f) uniform writeonly image2D diffuse_out;
layout(set = 0, binding = 12, rgba16f) uniform writeonly image2D specular_out;
layout(push_constant) uniform PushBlock { GiTrace t; } push;

// Interleaved gradient noise (Jimenez 2014, "Next Generation Post Processing in Call of Duty:
// Advanced Warfare"): a per-pixel value in [0, 1) whose 3x3 neighbourhoods are well spread.
float ign(vec2 q) {
    return fract(52.9829189 * fract(dot(q, vec2(0.06711056, 0.00583715))));
}

void main() {
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(diffuse_out);
    if (q.x >= size.x || q.y >= size.y) return;
    ivec2 full = textureSize(depth_tex, 0);
    int scale = max(int(push.t.pad.x), 1);
    ivec2 p = min(q * scale, full - 1);
    float depth = texelFetch(depth_tex, p, 0).r;
    // Background (reverse-Z: depth 0) and unlit shading have no indirect light.
    if (depth <= 0.0 || frame.f.counts.y == 2u) {
        imageStore(diffuse_out, q, vec4(0.0, 0.0, 0.0, 1.0));
        imageStore(specular_out, q, vec4(0.0));
        return;
    }
    vec2 uv = (vec2(p) + 0.5) / vec2(full);
    vec3 pos = reconstruct_position(frame.f.inv_view_proj, uv, depth);
    vec3 n = decode_normal(texelFetch(normal_tex, p, 0).rg);
    float turn = 0.0;
    if (push.t.pad.y > 0.5) turn = 6.2831853 * fract(ign(vec2(q)) + 0.618034 * float(frame.f.counts.w % 1024u));
    vec4 gd = gi_diffuse(gi_volume, push.t, pos, n, turn);
    vec3 spec = vec3(0.0);
    if ((uint(push.t.bias.w) & 2u) != 0u) {
        vec4 mat = texelFetch(material_tex, p, 0);
        // Blinn-Phong shininess s ~ a Gaussian lobe of width sqrt(2 / (s + 2)); PBR: roughness^2.
        bool pbr = frame.f.counts.y == 3u;
        float tan_half = clamp(pbr ? mat.b * mat.b : sqrt(2.0 / (decode_shininess(mat.r) + 2.0)), 0.03, 1.0);
        spec = gi_specular(gi_volume, push.t, pos, n, normalize(-pos), tan_half);
    }
    imageStore(diffuse_out, q, vec4(finite_or_zero(gd.rgb), clamp(gd.a, 0.0, 1.0)));
    imageStore(specular_out, q, vec4(finite_or_zero(spec), 1.0));
}

#version 460
// GPU voxelization -> render volume, inside the frame: each packed R32_UINT colour texel of the
// voxelizer (sRGB rgb in bits 0..23, hit count in 24..31, 0 = empty) becomes one texel of the
// renderer's RGBA16F colour volume (linear rgb, alpha 1 where occupied, 0 where empty), the same
// values the readback path uploads as RGBA8 sRGB. Invocation (0,0,0) also resets the vertex
// count of the face list's indirect draw (voxel_faces appends to it after this pass).

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(set = 0, binding = 0, r32ui) uniform readonly uimage3D packed_color;
layout(set = 0, binding = 1, rgba16f) uniform writeonly image3D color_out;
layout(set = 0, binding = 2, std430) buffer IndirectBlock { uint vertex_count; uint instance_count; uint first_vertex; uint first_instance; } draw;

vec3 srgb_decode(vec3 c) {
    return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), greaterThan(c, vec3(0.04045)));
}

void main() {
    ivec3 p = ivec3(gl_GlobalInvocationID);
    if (p == ivec3(0)) {
        draw.vertex_count = 0u;
        draw.instance_count = 1u;
        draw.first_vertex = 0u;
        draw.first_instance = 0u;
    }
    if (any(greaterThanEqual(p, imageSize(color_out)))) return;
    uint c = imageLoad(packed_color, p).r;
    vec4 o = vec4(0.0);
    if (c != 0u) {
        vec3 s = vec3(float(c & 255u), float((c >> 8) & 255u), float((c >> 16) & 255u)) / 255.0;
        o = vec4(srgb_decode(s), 1.0);
    }
    imageStore(color_out, p, o);
}

// World-from-volume axes of a volume's push block (src/gpu_types.rs VolumePush::set_axes): a
// unit quaternion stored as its three smallest components (window_axes.zw, clip_box.w as f32
// bits) and the index of the largest (positive, rebuilt from the unit length) in
// dims.w >> VOLUME_QUAT_SHIFT; with VOLUME_MIRRORED the z axis is negated after the turn.
#ifndef VOLUME_AXES_GLSL
#define VOLUME_AXES_GLSL

// The rotation of the unit quaternion whose components other than the k-th are s (in order),
// the k-th positive; z negated when mirrored.
mat3 quat_axes(vec3 s, uint k, bool mirrored) {
    float big = sqrt(max(1.0 - dot(s, s), 0.0));
    vec4 q = k == 0u ? vec4(big, s) : (k == 1u ? vec4(s.x, big, s.yz) : (k == 2u ? vec4(s.xy, big, s.z) : vec4(s, big)));
    float x = q.x, y = q.y, z = q.z, w = q.w;
    mat3 m = mat3(
        1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y + w * z), 2.0 * (x * z - w * y),
        2.0 * (x * y - w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z + w * x),
        2.0 * (x * z + w * y), 2.0 * (y * z - w * x), 1.0 - 2.0 * (x * x + y * y));
    if (mirrored) m[2] = -m[2];
    return m;
}

mat3 volume_axes_of(VolumePush v) {
    vec3 s = vec3(v.window_axes.zw, uintBitsToFloat(v.clip_box.w));
    return quat_axes(s, (v.dims.w >> VOLUME_QUAT_SHIFT) & 3u, (v.dims.w & VOLUME_MIRRORED) != 0u);
}

// The clip box (volume-normalised) packed as unorm16 pairs per axis in clip_box.xyz.
vec3 volume_clip_lo(VolumePush v) { return vec3(unpackUnorm2x16(v.clip_box.x).x, unpackUnorm2x16(v.clip_box.y).x, unpackUnorm2x16(v.clip_box.z).x); }
vec3 volume_clip_hi(VolumePush v) { return vec3(unpackUnorm2x16(v.clip_box.x).y, unpackUnorm2x16(v.clip_box.y).y, unpackUnorm2x16(v.clip_box.z).y); }
#endif

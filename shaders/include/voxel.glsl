// Voxel grid helpers shared by the voxel passes: dominant-axis swizzles, the triangle / box
// overlap test and packed running averages.
#ifndef VOXEL_GLSL
#define VOXEL_GLSL

// Projection of a grid-space point onto the plane of `axis` (the triangle's dominant normal
// axis): (u, v) are the two other axes in cyclic order, w is `axis` (the depth).
vec3 to_axis(vec3 p, uint axis) {
    if (axis == 0u) return p.yzx;
    if (axis == 1u) return p.zxy;
    return p;
}
// Inverse of to_axis.
vec3 from_axis(vec3 q, uint axis) {
    if (axis == 0u) return q.zxy;
    if (axis == 1u) return q.yzx;
    return q;
}
ivec3 from_axis_i(ivec3 q, uint axis) {
    if (axis == 0u) return q.zxy;
    if (axis == 1u) return q.yzx;
    return q;
}

// Separating-axis overlap of the closed triangle (a, b, c) and the closed box centre +- half,
// after T. Akenine-Moeller, "Fast 3D Triangle-Box Overlap Testing", Journal of Graphics Tools
// 6(1), 2001: 3 box normals, the triangle normal, 9 edge x box-axis cross products. An axis
// separates only when the projections are strictly disjoint, so touching counts as overlap (the
// closed-box rule of src/voxel/tribox.rs). Nothing is normalised or divided: degenerate
// triangles give zero axes, which never separate.
bool sep_axis(float p0, float p1, float p2, float r) {
    return min(p0, min(p1, p2)) > r || max(p0, max(p1, p2)) < -r;
}

bool tri_box_overlap(vec3 a, vec3 b, vec3 c, vec3 centre, vec3 half_size) {
    vec3 lo = min(a, min(b, c));
    vec3 hi = max(a, max(b, c));
    if (any(greaterThan(lo, centre + half_size)) || any(lessThan(hi, centre - half_size))) return false;
    vec3 v0 = a - centre;
    vec3 v1 = b - centre;
    vec3 v2 = c - centre;
    vec3 e[3] = vec3[3](b - a, c - b, a - c);
    vec3 n = cross(e[0], e[1]);
    float s = dot(n, v0);
    float r = dot(abs(n), half_size);
    if (s > r || s < -r) return false;
    for (int i = 0; i < 3; ++i) {
        vec3 ed = e[i];
        vec3 f = abs(ed);
        // X x e = (0, -ez, ey)
        if (sep_axis(-ed.z * v0.y + ed.y * v0.z, -ed.z * v1.y + ed.y * v1.z, -ed.z * v2.y + ed.y * v2.z, f.z * half_size.y + f.y * half_size.z)) return false;
        // Y x e = (ez, 0, -ex)
        if (sep_axis(ed.z * v0.x - ed.x * v0.z, ed.z * v1.x - ed.x * v1.z, ed.z * v2.x - ed.x * v2.z, f.z * half_size.x + f.x * half_size.z)) return false;
        // Z x e = (-ey, ex, 0)
        if (sep_axis(-ed.y * v0.x + ed.x * v0.y, -ed.y * v1.x + ed.x * v1.y, -ed.y * v2.x + ed.x * v2.y, f.y * half_size.x + f.x * half_size.y)) return false;
    }
    return true;
}

// Running average packed in one R32_UINT texel: rgb (8 bits each, 0..1) in bits 0..23, the
// number of samples (saturating at 255) in bits 24..31. Zero means "empty".
uint avg_pack(vec3 v, uint n) {
    uvec3 q = uvec3(round(clamp(v, 0.0, 1.0) * 255.0));
    return q.r | (q.g << 8) | (q.b << 16) | (n << 24);
}
vec3 avg_value(uint packed_value) {
    return vec3(uvec3(packed_value, packed_value >> 8, packed_value >> 16) & 255u) / 255.0;
}
uint avg_next(uint cur, vec3 v) {
    uint n = cur >> 24;
    if (n >= 255u) return cur;
    vec3 m = (avg_value(cur) * float(n) + v) / float(n + 1u);
    return avg_pack(m, n + 1u);
}
// Compare-and-swap running average (after C. Crassin and S. Green, "Octree-Based Sparse
// Voxelization Using the GPU Hardware Rasterizer", OpenGL Insights, 2012). The first successful
// swap makes the texel non-zero, so occupancy never depends on the loop finishing.
#define VOXEL_ATOMIC_AVG(img, p, v) { \
    uint prev_ = 0u; \
    uint next_ = avg_pack(v, 1u); \
    for (int it_ = 0; it_ < 1024; ++it_) { \
        uint cur_ = imageAtomicCompSwap(img, p, prev_, next_); \
        if (cur_ == prev_) break; \
        prev_ = cur_; \
        next_ = avg_next(cur_, v); \
        if (next_ == cur_) break; \
    } \
}

#endif

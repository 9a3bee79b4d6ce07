// (u, v, layer) of direction `r` in a 6-layer cube array, +X -X +Y -Y +Z -Z, in the face
// orientation of a loaded cubemap sky: shared by the sky (sky_color.glsl) and IBL (ibl.glsl).
#ifndef CUBE_COORD_GLSL
#define CUBE_COORD_GLSL
// The inverse of ibl.glsl's cube_dir.
vec3 cube_coord(vec3 r) {
    vec3 m = abs(r);
    float layer;
    vec2 sc;
    if (m.x >= m.y && m.x >= m.z) {
        layer = r.x > 0.0 ? 0.0 : 1.0;
        sc = vec2(r.x > 0.0 ? -r.z : r.z, -r.y) / m.x;
    } else if (m.y >= m.z) {
        layer = r.y > 0.0 ? 2.0 : 3.0;
        sc = vec2(r.x, r.y > 0.0 ? r.z : -r.z) / m.y;
    } else {
        layer = r.z > 0.0 ? 4.0 : 5.0;
        sc = vec2(r.z > 0.0 ? r.x : -r.x, -r.y) / m.z;
    }
    return vec3(sc * 0.5 + 0.5, layer);
}
#endif

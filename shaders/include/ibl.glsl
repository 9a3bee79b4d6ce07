// Image-based lighting helpers (ibl_*.comp passes and lighting.comp under WITH_IBL). Mirrored on
// the CPU by src/render/ibl.rs, which unit-tests the SH projection and the BRDF LUT.
//   Cube layout: a 6-layer 2D array, +X -X +Y -Y +Z -Z, the same face orientation as the loaded
//   cubemap sky (sky_color.glsl); directions are world-oriented (camera-relative positions).
//   Specular: split sum (Karis 2013, "Real Shading in Unreal Engine 4"): a GGX-prefiltered
//   environment per roughness mip (n = v = r assumption) times F0 * A + B from a BRDF LUT.
//   Diffuse: irradiance from 9 SH coefficients of the radiance, convolved with the clamped
//   cosine (Ramamoorthi & Hanrahan 2001, "An Efficient Representation for Irradiance
//   Environment Maps": A0 = pi, A1 = 2pi/3, A2 = pi/4).
#ifndef IBL_GLSL
#define IBL_GLSL

// Direction through texel coordinate `uv` in [0, 1]^2 of cube face `face`.
vec3 cube_dir(uint face, vec2 uv) {
    vec2 c = uv * 2.0 - 1.0;
    vec3 d;
    if (face == 0u) d = vec3(1.0, -c.y, -c.x);
    else if (face == 1u) d = vec3(-1.0, -c.y, c.x);
    else if (face == 2u) d = vec3(c.x, 1.0, c.y);
    else if (face == 3u) d = vec3(c.x, -1.0, -c.y);
    else if (face == 4u) d = vec3(c.x, -c.y, 1.0);
    else d = vec3(-c.x, -c.y, -1.0);
    return normalize(d);
}

#include "cube_coord.glsl"

// Real SH basis up to band 2 (9 functions) at unit direction d.
void sh9_basis(vec3 d, out float b[9]) {
    b[0] = 0.282095;
    b[1] = 0.488603 * d.y;
    b[2] = 0.488603 * d.z;
    b[3] = 0.488603 * d.x;
    b[4] = 1.092548 * d.x * d.y;
    b[5] = 1.092548 * d.y * d.z;
    b[6] = 0.315392 * (3.0 * d.z * d.z - 1.0);
    b[7] = 1.092548 * d.x * d.z;
    b[8] = 0.546274 * (d.x * d.x - d.y * d.y);
}

// Cosine-lobe convolution factor of SH band l (Ramamoorthi & Hanrahan 2001).
float sh_band_factor(int i) {
    return i == 0 ? PI : (i < 4 ? 2.0 * PI / 3.0 : PI / 4.0);
}

// Solid angle of texel (x, y) of a cube face `side` texels wide (exact, from the area of the
// projected square: the integral of (1 + u^2 + v^2)^-3/2, Driscoll's formula).
float cube_texel_solid_angle(vec2 texel, float side) {
    vec2 a = (texel / side) * 2.0 - 1.0;
    vec2 b = ((texel + 1.0) / side) * 2.0 - 1.0;
    #define SA_TERM(x, y) atan((x) * (y), sqrt((x) * (x) + (y) * (y) + 1.0))
    return SA_TERM(a.x, a.y) - SA_TERM(a.x, b.y) - SA_TERM(b.x, a.y) + SA_TERM(b.x, b.y);
    #undef SA_TERM
}

// Van der Corput radical inverse / Hammersley point i of n.
vec2 hammersley(uint i, uint n) {
    uint b = bitfieldReverse(i);
    return vec2((float(i) + 0.5) / float(n), float(b) * 2.3283064365386963e-10);
}

// GGX half vector (alpha = roughness^2) around +Z for sample xi.
vec3 ggx_half_vector(vec2 xi, float a) {
    float phi = 2.0 * PI * xi.x;
    float cos_t = sqrt((1.0 - xi.y) / (1.0 + (a * a - 1.0) * xi.y));
    float sin_t = sqrt(max(1.0 - cos_t * cos_t, 0.0));
    return vec3(sin_t * cos(phi), sin_t * sin(phi), cos_t);
}

// An orthonormal basis around n (tangent, bitangent).
void basis_of(vec3 n, out vec3 t, out vec3 b) {
    vec3 up = abs(n.z) < 0.999 ? vec3(0.0, 0.0, 1.0) : vec3(1.0, 0.0, 0.0);
    t = normalize(cross(up, n));
    b = cross(n, t);
}

#endif

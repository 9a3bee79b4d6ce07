// G-buffer encoding shared by every pass that writes or reads it.
//   normal  : RG16F   octahedral-encoded world-space (camera-relative) unit normal
//   albedo  : RGBA8 sRGB   rgb albedo, a specular intensity
//   material: RGBA8    r shininess/1024 (sqrt-encoded), g metallic, b roughness, a occlusion
//   emissive: RGBA16F  rgb emitted radiance
// Positions are reconstructed from depth with the inverse view-projection (nothing stored).
#ifndef GBUFFER_GLSL
#define GBUFFER_GLSL

// Octahedral normal encoding (Cigolle et al. 2014, "A Survey of Efficient Representations for
// Independent Unit Vectors", JCGT 3(2)).
vec2 oct_wrap(vec2 v) {
    return (1.0 - abs(v.yx)) * vec2(v.x >= 0.0 ? 1.0 : -1.0, v.y >= 0.0 ? 1.0 : -1.0);
}

vec2 encode_normal(vec3 n) {
    n /= max(abs(n.x) + abs(n.y) + abs(n.z), 1e-20);
    return n.z >= 0.0 ? n.xy : oct_wrap(n.xy);
}

vec3 decode_normal(vec2 e) {
    vec3 n = vec3(e.xy, 1.0 - abs(e.x) - abs(e.y));
    float t = clamp(-n.z, 0.0, 1.0);
    n.x += n.x >= 0.0 ? -t : t;
    n.y += n.y >= 0.0 ? -t : t;
    return normalize(n);
}

float encode_shininess(float s) { return sqrt(clamp(s, 0.0, 1024.0) / 1024.0); }
float decode_shininess(float e) { return max(e * e * 1024.0, 1.0); }

// Camera-relative position from reverse-Z depth and the pixel's UV.
vec3 reconstruct_position(mat4 inv_view_proj, vec2 uv, float depth) {
    vec4 clip = vec4(uv * 2.0 - 1.0, depth, 1.0);
    vec4 p = inv_view_proj * clip;
    return p.xyz / p.w;
}

#endif

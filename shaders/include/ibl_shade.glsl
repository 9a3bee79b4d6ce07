// Environment light of one G-buffer pixel (lighting.comp, WITH_IBL): the split-sum specular
// (prefiltered cube mip by roughness x (F0 A + B) from the BRDF LUT, Karis 2013) and the SH
// diffuse irradiance (Ramamoorthi & Hanrahan 2001). `params`: IblPush.params of the lighting
// pass (x specular scale, y diffuse scale, z the specular cube's last mip = roughness 1).
#ifndef IBL_SHADE_GLSL
#define IBL_SHADE_GLSL
#include "brdf.glsl"
#include "ibl.glsl"

// Irradiance E(n) from the 9 radiance coefficients in texels 0..8 of `sh` (a constant sky of
// radiance L gives pi L; the Lambertian exit radiance is albedo E / pi).
vec3 sh_irradiance(sampler2D sh, vec3 n) {
    float b[9];
    sh9_basis(n, b);
    vec3 e = vec3(0.0);
    for (int k = 0; k < 9; ++k) e += sh_band_factor(k) * b[k] * texelFetch(sh, ivec2(k, 0), 0).rgb;
    return max(e, vec3(0.0));
}

// Cook-Torrance metallic-roughness under the environment (exit radiance).
vec3 ibl_pbr(sampler2DArray spec, sampler2D sh, sampler2D lut, vec4 params, vec3 n, vec3 v, vec3 albedo, float metallic, float roughness) {
    float ndv = clamp(dot(n, v), PBR_MIN_COS, 1.0);
    float r = clamp(roughness, PBR_MIN_ROUGHNESS, 1.0);
    vec3 f0 = mix(vec3(0.04), albedo, metallic);
    vec2 ab = textureLod(lut, vec2(ndv, r), 0.0).rg;
    vec3 spec_albedo = f0 * ab.x + ab.y;
    vec3 refl = reflect(-v, n);
    vec3 env = textureLod(spec, cube_coord(refl), r * params.z).rgb;
    // The diffuse lobe gets what the specular lobe leaves (as pbr_direct's kd), metals none.
    vec3 kd = (1.0 - spec_albedo) * (1.0 - metallic);
    return params.x * env * spec_albedo + params.y * kd * albedo * sh_irradiance(sh, n) / PI;
}

// Blinn-Phong / Phong: the diffuse irradiance replaces the flat ambient.
vec3 ibl_lambert(sampler2D sh, vec4 params, vec3 n, vec3 albedo) {
    return params.y * albedo * sh_irradiance(sh, n) / PI;
}

#endif

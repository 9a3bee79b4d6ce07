// Cook-Torrance metallic-roughness BRDF (the glTF 2.0 model), used by the lighting pass in
// PBR mode. Mirrored on the CPU by src/render/brdf.rs (unit-tested there for energy and
// finiteness at the extremes).
//   f = kd * albedo / PI + D * V * F
//   D: GGX / Trowbridge-Reitz normal distribution (Walter et al. 2007, "Microfacet Models for
//      Refraction through Rough Surfaces", EGSR), alpha = roughness^2 (Burley 2012; Karis 2013,
//      "Real Shading in Unreal Engine 4", SIGGRAPH course notes).
//   V: height-correlated Smith visibility G2 / (4 n.l n.v) (Heitz 2014, "Understanding the
//      Masking-Shadowing Function in Microfacet-Based BRDFs", JCGT 3(2), eq. 99).
//   F: Schlick's Fresnel with F0 = mix(0.04, albedo, metallic) (Schlick 1994; Karis 2013).
//   kd = (1 - F(n.v)) * (1 - metallic): the diffuse lobe gets only the energy the specular
//      reflection leaves at this view angle (F(n.v) approximates the specular directional
//      albedo; the per-light (1 - F(v.h)) form reflects up to 1.4x the incident energy at
//      grazing view, see the quadrature test in brdf.rs), and metals have none.
#ifndef BRDF_GLSL
#define BRDF_GLSL

// Perceptual roughness is clamped so alpha^2 stays representable in fp32 and D stays finite
// at roughness 0 (a mirror would be a delta; Filament uses the same floor).
const float PBR_MIN_ROUGHNESS = 0.045;
// n.v / n.l floor: grazing view or light must not divide by zero.
const float PBR_MIN_COS = 1e-4;

float d_ggx(float ndh, float a2) {
    float d = ndh * ndh * (a2 - 1.0) + 1.0;
    return a2 / max(PI * d * d, 1e-12);
}

float v_smith_ggx_correlated(float ndv, float ndl, float a2) {
    float gv = ndl * sqrt(ndv * ndv * (1.0 - a2) + a2);
    float gl = ndv * sqrt(ndl * ndl * (1.0 - a2) + a2);
    return 0.5 / max(gv + gl, 1e-12);
}

vec3 f_schlick(vec3 f0, float vdh) {
    float f = pow(1.0 - clamp(vdh, 0.0, 1.0), 5.0);
    return f0 + (1.0 - f0) * f;
}

// Outgoing radiance factor for one light: BRDF * n.l (multiply by the light's radiance).
vec3 pbr_direct(vec3 n, vec3 v, vec3 l, vec3 albedo, float metallic, float roughness) {
    float ndl = dot(n, l);
    if (ndl <= 0.0) return vec3(0.0);
    float ndv = max(dot(n, v), PBR_MIN_COS);
    ndl = max(ndl, PBR_MIN_COS);
    vec3 hv = v + l;
    float hl = length(hv);
    // v = -l (light exactly behind the viewer's back-scatter direction): any unit h works.
    vec3 h = hl > 1e-6 ? hv / hl : n;
    float ndh = clamp(dot(n, h), 0.0, 1.0);
    float vdh = clamp(dot(v, h), 0.0, 1.0);
    float r = clamp(roughness, PBR_MIN_ROUGHNESS, 1.0);
    float a = r * r;
    float a2 = a * a;
    vec3 f0 = mix(vec3(0.04), albedo, metallic);
    vec3 F = f_schlick(f0, vdh);
    vec3 spec = d_ggx(ndh, a2) * v_smith_ggx_correlated(ndv, ndl, a2) * F;
    vec3 kd = (1.0 - f_schlick(f0, ndv)) * (1.0 - metallic);
    return (kd * albedo / PI + spec) * ndl;
}

// Response to a uniform (ambient) environment: the specular lobe's directional albedo is
// approximated by F0 and the diffuse lobe gets the rest, so metals do not turn black under
// ambient light only and the sum never exceeds 1.
vec3 pbr_ambient(vec3 albedo, float metallic) {
    vec3 f0 = mix(vec3(0.04), albedo, metallic);
    return albedo * (1.0 - metallic) * (1.0 - f0) + f0;
}

#endif

// Declarations every pass shares.
#ifndef COMMON_GLSL
#define COMMON_GLSL
#extension GL_GOOGLE_include_directive : require
#include "gpu_types.glsl"

const float PI = 3.14159265358979;

// Replaces NaN/Inf (from HDR filtering or degenerate input) by zero.
vec3 finite_or_zero(vec3 c) {
    bvec3 bad = bvec3(isnan(c.x) || isinf(c.x), isnan(c.y) || isinf(c.y), isnan(c.z) || isinf(c.z));
    return mix(c, vec3(0.0), bad);
}

float luminance(vec3 c) { return dot(c, vec3(0.2126, 0.7152, 0.0722)); }
#endif

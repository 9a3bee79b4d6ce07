#version 460
#extension GL_GOOGLE_include_directive : require
// Lighting pass variant: with_shadows (body in include/lighting_main.glsl).
#define WITH_SHADOWS
#include "lighting_main.glsl"

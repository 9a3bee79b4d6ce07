#version 460
#extension GL_GOOGLE_include_directive : require
// Lighting pass variant: atlas (cascades / spot-light shadow cells; body in include/lighting_main.glsl).
#define WITH_SHADOWS
#define WITH_SHADOW_ATLAS
#include "lighting_main.glsl"

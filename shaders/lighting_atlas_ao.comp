#version 460
#extension GL_GOOGLE_include_directive : require
// Lighting pass variant: atlas + ao (cascades / spot-light shadow cells; body in include/lighting_main.glsl).
#define WITH_SHADOWS
#define WITH_SHADOW_ATLAS
#define WITH_AO
#include "lighting_main.glsl"

#version 460
#extension GL_GOOGLE_include_directive : require
// Lighting pass variant: tiled + shadow (body in include/lighting_main.glsl).
#define WITH_TILES
#define WITH_SHADOWS
#include "lighting_main.glsl"

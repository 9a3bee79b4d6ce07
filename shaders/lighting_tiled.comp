#version 460
#extension GL_GOOGLE_include_directive : require
// Lighting pass variant: tiled (body in include/lighting_main.glsl).
#define WITH_TILES
#include "lighting_main.glsl"

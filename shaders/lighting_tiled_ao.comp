#version 460
#extension GL_GOOGLE_include_directive : require
// Lighting pass variant: tiled + ao (body in include/lighting_main.glsl).
#define WITH_TILES
#define WITH_AO
#include "lighting_main.glsl"

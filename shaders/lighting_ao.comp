#version 460
#extension GL_GOOGLE_include_directive : require
// Lighting pass variant: with_ao (body in include/lighting_main.glsl).
#define WITH_AO
#include "lighting_main.glsl"

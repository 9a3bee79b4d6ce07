#version 460
#extension GL_GOOGLE_include_directive : require
// Lighting pass variant without shadows or AO (body in include/lighting_main.glsl).
#include "lighting_main.glsl"

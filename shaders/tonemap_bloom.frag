#version 460
#extension GL_GOOGLE_include_directive : require
// Tone mapping with bloom added, manual exposure.
#define WITH_BLOOM
#include "tonemap_main.glsl"

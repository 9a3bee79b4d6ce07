#version 460
#extension GL_GOOGLE_include_directive : require
// Tone mapping with bloom and automatic exposure.
#define WITH_BLOOM
#define WITH_AUTO_EXPOSURE
#include "tonemap_main.glsl"

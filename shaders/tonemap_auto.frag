#version 460
#extension GL_GOOGLE_include_directive : require
// Tone mapping with automatic exposure.
#define WITH_AUTO_EXPOSURE
#include "tonemap_main.glsl"

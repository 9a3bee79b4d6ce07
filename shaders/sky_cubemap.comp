#version 460
#extension GL_GOOGLE_include_directive : require
// The sky from a cubemap.
#define WITH_CUBEMAP
#include "sky_main.glsl"

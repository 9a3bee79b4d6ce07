#version 460
#extension GL_GOOGLE_include_directive : require
// The sky from an equirectangular image.
#define WITH_EQUIRECT
#include "sky_main.glsl"

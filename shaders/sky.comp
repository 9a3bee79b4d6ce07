#version 460
#extension GL_GOOGLE_include_directive : require
// The procedural sky.

#include "sky_main.glsl"

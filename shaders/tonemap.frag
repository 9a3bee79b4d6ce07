#version 460
#extension GL_GOOGLE_include_directive : require
// Tone mapping without bloom, manual exposure.
#include "tonemap_main.glsl"

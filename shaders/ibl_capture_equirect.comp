#version 460
#extension GL_GOOGLE_include_directive : require
// IBL capture: An equirectangular sky into the environment cube.
#define WITH_EQUIRECT
#include "ibl_capture_main.glsl"

#version 460
#extension GL_GOOGLE_include_directive : require
// IBL capture: A cubemap sky into the environment cube.
#define WITH_CUBEMAP
#include "ibl_capture_main.glsl"

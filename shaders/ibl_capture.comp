#version 460
#extension GL_GOOGLE_include_directive : require
// IBL capture: The procedural sky into the environment cube.
#include "ibl_capture_main.glsl"

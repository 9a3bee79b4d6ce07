#version 460
#extension GL_GOOGLE_include_directive : require
// GPU voxelizer geometry stage, triangles enlarged here (body in include/voxelize_geom.glsl).
#include "voxelize_geom.glsl"

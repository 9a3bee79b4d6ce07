#version 460
#extension GL_GOOGLE_include_directive : require
// GPU voxelizer geometry stage for pipelines with hardware conservative rasterization
// (VK_EXT_conservative_rasterization, overestimate): no enlargement in the shader.
#define HW_CONSERVATIVE
#include "voxelize_geom.glsl"

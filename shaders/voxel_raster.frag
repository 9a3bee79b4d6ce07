#version 460
#extension GL_GOOGLE_include_directive : require
// Cube faces of voxel_raster into the G-buffer.
#include "common.glsl"
#define VOLUME_GBUFFER_OUT
#define VOLUME_NO_PAGES
#include "volume.glsl"

layout(location = 0) flat in vec3 g_normal;
layout(location = 1) flat in vec3 g_albedo;

void main() {
    write_voxel_gbuffer(normalize(g_normal), g_albedo);
}

#version 460
#extension GL_GOOGLE_include_directive : require
// The back faces of a volume's box (36 vertices, drawn with front faces culled), so that
// volume_march.frag runs only on pixels the box covers, each once. Used while the camera is
// well outside the box; otherwise the full-screen triangle is drawn instead. The box is turned
// by the volume's axes (volume.glsl's volume_axes, repeated: that file needs set 1).
#include "common.glsl"
#include "volume_axes.glsl"

layout(set = 0, binding = 0) uniform FrameBlock { FrameConstants f; } frame;
layout(push_constant) uniform VolumePushBlock { VolumePush v; } push;

// Corners (bit 0 x, bit 1 y, bit 2 z) of 12 outward counter-clockwise triangles.
const int CORNER[36] = int[36](0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4, 2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5);

void main() {
    int c = CORNER[gl_VertexIndex];
    vec3 f = vec3(float(c & 1), float((c >> 1) & 1), float((c >> 2) & 1));
    vec3 p = push.v.origin.xyz + volume_axes_of(push.v) * (f * vec3(push.v.dims.xyz) * push.v.voxel_size.xyz);
    gl_Position = frame.f.view_proj * vec4(p, 1.0);
}

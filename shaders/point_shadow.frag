#version 460
// Point-cloud shadow discs: the quad cut to its disc (depth only).
layout(location = 0) in vec2 v_corner;

void main() {
    if (dot(v_corner, v_corner) > 1.0) discard;
}

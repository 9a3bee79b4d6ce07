// GPU voxelizer, geometry stage (included by voxelize.geom and, with HW_CONSERVATIVE, by
// voxelize_hw.geom). Per triangle (grid space): pick the dominant axis of its normal,
// project orthographically along it onto the (u, v) pixel plane (1 pixel = 1 voxel column), and
// enlarge it for conservative coverage. Where the device has VK_EXT_conservative_rasterization
// (HW_CONSERVATIVE: the pipeline overestimates), the projected triangle is emitted as it is;
// otherwise (lavapipe) the enlargement is done here, after J. Hasselgren, T. Akenine-Moeller and L. Ohlsson, "Conservative
// Rasterization", GPU Gems 2, ch. 42 (2005): every edge line is pushed outwards by the pixel's
// half-diagonal extent (|n.x| + |n.y|) / 2 and the new corners are the intersections of adjacent
// pushed edges. The enlarged triangle overshoots at sharp corners, so the (equally enlarged)
// bounding rectangle is passed on and the fragment stage discards pixels outside it. Triangles
// that are (nearly) degenerate in the projection, or whose corners would move far away, emit the
// bounding rectangle as a quad instead. The fragment stage computes the depth range per pixel
// and runs the exact triangle/box test, so coverage here only has to be a superset.
#include "gpu_types.glsl"
#include "voxel.glsl"

layout(triangles) in;
layout(triangle_strip, max_vertices = 4) out;

layout(push_constant) uniform PushBlock { VoxelizePush p; } push;

layout(location = 0) in vec3 v_grid[];
layout(location = 1) in vec2 v_uv[];

layout(location = 0) flat out vec3 g_a;
layout(location = 1) flat out vec3 g_b;
layout(location = 2) flat out vec3 g_c;
layout(location = 3) flat out vec4 g_rect;
layout(location = 4) flat out uint g_axis;
layout(location = 5) flat out vec4 g_uv_ab;
layout(location = 6) flat out vec2 g_uv_c;
layout(location = 7) flat out vec3 g_normal;

vec4 s_rect;
uint s_axis;
vec3 s_normal;

// Outputs are undefined after EmitVertex, so every vertex writes all of them.
void emit(vec2 pix) {
    float side = float(push.p.dims.w);
    g_rect = s_rect;
    g_axis = s_axis;
    g_normal = s_normal;
    g_a = v_grid[0];
    g_b = v_grid[1];
    g_c = v_grid[2];
    g_uv_ab = vec4(v_uv[0], v_uv[1]);
    g_uv_c = v_uv[2];
    gl_Position = vec4(pix / side * 2.0 - 1.0, 0.0, 1.0);
    EmitVertex();
}

void main() {
    vec3 a = v_grid[0];
    vec3 b = v_grid[1];
    vec3 c = v_grid[2];
    if (any(isnan(a + b + c)) || any(isinf(a + b + c))) return;
    vec3 n = cross(b - a, c - a);
    vec3 an = abs(n);
    uint axis = (an.x >= an.y && an.x >= an.z) ? 0u : (an.y >= an.z ? 1u : 2u);
    // World-space normal: grid = world / size per axis, so n_world ~ n_grid / size.
    vec3 nw = n / push.p.voxel_size.xyz;
    float nl = length(nw);
    vec3 normal = nl > 0.0 ? nw / nl : vec3(0.0);
    float eps = push.p.origin.w;
    vec2 p[3] = vec2[3](to_axis(a, axis).xy, to_axis(b, axis).xy, to_axis(c, axis).xy);
    vec2 lo = min(p[0], min(p[1], p[2]));
    vec2 hi = max(p[0], max(p[1], p[2]));
    vec4 rect = vec4(lo - eps, hi + eps);
    float area = (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[1].y - p[0].y) * (p[2].x - p[0].x);
    float h = 0.5 + eps;
    bool quad = abs(area) <= 1e-6 * max(1.0, dot(hi - lo, hi - lo));
    vec2 q[3];
    if (!quad) {
#ifdef HW_CONSERVATIVE
        // The rasterizer overestimates: every pixel the triangle touches gets a fragment.
        q = p;
#else
        if (area < 0.0) {
            vec2 t = p[1];
            p[1] = p[2];
            p[2] = t;
        }
        // Edge i runs p[i] -> p[i+1]; inside is dot(nrm, x) + d >= 0.
        vec3 line[3];
        for (int i = 0; i < 3; ++i) {
            vec2 e = p[(i + 1) % 3] - p[i];
            vec2 nrm = vec2(-e.y, e.x);
            float d = -dot(nrm, p[i]) + h * (abs(nrm.x) + abs(nrm.y));
            line[i] = vec3(nrm, d);
        }
        for (int i = 0; i < 3; ++i) {
            vec3 l1 = line[(i + 2) % 3];
            vec3 l2 = line[i];
            float det = l1.x * l2.y - l1.y * l2.x;
            q[i] = vec2(l1.y * l2.z - l2.y * l1.z, l2.x * l1.z - l1.x * l2.z) / det;
            // A corner far outside the enlarged rectangle (very sharp angle): use the quad.
            vec2 o = max(rect.xy - 1.0 - q[i], q[i] - rect.zw - 1.0);
            if (isnan(q[i].x) || isnan(q[i].y) || max(o.x, o.y) > 64.0) quad = true;
        }
#endif
    }
    s_rect = rect;
    s_axis = axis;
    s_normal = normal;
    if (quad) {
        vec2 l = lo - h;
        vec2 u = hi + h;
        emit(vec2(l.x, l.y));
        emit(vec2(u.x, l.y));
        emit(vec2(l.x, u.y));
        emit(vec2(u.x, u.y));
    } else {
        emit(q[0]);
        emit(q[1]);
        emit(q[2]);
    }
    EndPrimitive();
}

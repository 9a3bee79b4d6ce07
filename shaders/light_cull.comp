#version 460
#extension GL_GOOGLE_include_directive : require
// Tiled light culling (Harada et al. 2012, "Forward+"; Andersson 2009, "Parallel Graphics in
// Frostbite"): one workgroup per 16x16 tile finds the tile's view-depth bounds from the
// G-buffer depth, tests every light's bounding sphere against the tile's frustum (four side
// planes and the depth slab) and writes the sorted list of lights that
// may reach the tile. The sphere test is conservative: it may keep a light that misses the
// tile's pixels, never drops one that reaches them.
#include "common.glsl"
#include "gbuffer.glsl"
#include "light_tiles.glsl"

layout(local_size_x = 16, local_size_y = 16) in;
layout(set = 0, binding = 0) uniform FrameBlock { FrameConstants f; } frame;
layout(set = 0, binding = 1, std430) readonly buffer LightBlock { GpuLight l[]; } lights;
layout(set = 0, binding = 2) uniform sampler2D depth_tex;
layout(set = 0, binding = 3, r32ui) uniform writeonly uimage2D tile_out;

#define CHUNK 1024u
shared uint s_zmin;
shared uint s_zmax;
shared uint s_mask[CHUNK / 32u];
shared uint s_list[TILE_CAPACITY];
shared uint s_total;

// Reverse-Z: depth 1 is the near plane; 0.5 is a second plane in front of the camera (at twice
// the near distance for perspective, half way for orthographic cameras).
vec3 near_point(vec2 uv) { return reconstruct_position(frame.f.inv_view_proj, uv, 1.0); }
vec3 mid_point(vec2 uv) { return reconstruct_position(frame.f.inv_view_proj, uv, 0.5); }

void main() {
    uint t = gl_LocalInvocationIndex;
    ivec2 size = ivec2(frame.f.viewport.xy);
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 origin = ivec2(gl_WorkGroupID.xy) * TILE_SIZE;
    if (t == 0u) {
        s_zmin = floatBitsToUint(3.0e38);
        s_zmax = 0u;
        s_total = 0u;
    }
    barrier();
    vec3 fwd = normalize(mid_point(vec2(0.5)) - near_point(vec2(0.5)));
    if (p.x < size.x && p.y < size.y) {
        float depth = texelFetch(depth_tex, p, 0).r;
        if (depth > 0.0) {
            vec2 uv = (vec2(p) + 0.5) * frame.f.viewport.zw;
            // View depth is positive in front of the camera: its float bits order like uints.
            float z = max(dot(reconstruct_position(frame.f.inv_view_proj, uv, depth), fwd), 0.0);
            atomicMin(s_zmin, floatBitsToUint(z));
            atomicMax(s_zmax, floatBitsToUint(z));
        }
    }
    barrier();
    float zmin = uintBitsToFloat(s_zmin);
    float zmax = uintBitsToFloat(s_zmax);
    bool empty = zmin > zmax;
    // Side planes through the tile's edges (each from its two corners on the near plane and
    // one on a plane further out: through the camera for perspective, parallel to the view
    // axis for orthographic cameras), xyz the normal pointing out of the tile, w the offset.
    vec2 uv0 = vec2(origin) * frame.f.viewport.zw;
    vec2 uv1 = vec2(min(origin + TILE_SIZE, size)) * frame.f.viewport.zw;
    vec2 cuv[4] = vec2[4](uv0, vec2(uv1.x, uv0.y), uv1, vec2(uv0.x, uv1.y));
    vec3 centre = 0.5 * (near_point(0.5 * (uv0 + uv1)) + mid_point(0.5 * (uv0 + uv1)));
    vec4 planes[4];
    for (int k = 0; k < 4; ++k) {
        vec3 a = near_point(cuv[k]);
        vec3 b = near_point(cuv[(k + 1) % 4]);
        vec3 c = mid_point(cuv[k]);
        vec3 nrm = normalize(cross(b - a, c - a));
        if (dot(nrm, centre - a) > 0.0) nrm = -nrm;
        planes[k] = vec4(nrm, dot(nrm, a));
    }
    uint count = frame.f.counts.x;
    for (uint base = 0u; base < count && !empty; base += CHUNK) {
        if (t < CHUNK / 32u) s_mask[t] = 0u;
        barrier();
        for (uint j = t; j < CHUNK && base + j < count; j += 256u) {
            GpuLight L = lights.l[base + j];
            float r = L.ambient.w;
            bool hit = true;
            if (r >= 0.0 && uint(L.position.w) != LIGHT_DIRECTIONAL) {
                // Margin against rounding between here and the lighting pass.
                r = r * 1.001 + 1e-4;
                vec3 c = L.position.xyz;
                float z = dot(c, fwd);
                hit = z + r >= zmin && z - r <= zmax;
                for (int k = 0; k < 4; ++k) hit = hit && dot(planes[k].xyz, c) - planes[k].w <= r;
            }
            if (hit) atomicOr(s_mask[j / 32u], 1u << (j % 32u));
        }
        barrier();
        // Ordered compaction: word w's lights go after all lights of the words before it.
        if (t < CHUNK / 32u) {
            uint offset = s_total;
            for (uint w = 0u; w < t; ++w) offset += uint(bitCount(s_mask[w]));
            uint bits = s_mask[t];
            while (bits != 0u) {
                int b = findLSB(bits);
                bits &= bits - 1u;
                if (offset < TILE_CAPACITY) s_list[offset] = base + t * 32u + uint(b);
                offset += 1u;
            }
        }
        barrier();
        if (t == 0u) {
            uint added = 0u;
            for (uint w = 0u; w < CHUNK / 32u; ++w) added += uint(bitCount(s_mask[w]));
            s_total += added;
        }
        barrier();
    }
    uint total = s_total;
    uint header = total > TILE_CAPACITY ? TILE_OVERFLOW : total;
    uint value = t == 0u ? header : (t - 1u < min(total, TILE_CAPACITY) ? s_list[t - 1u] : 0u);
    imageStore(tile_out, tile_texel(origin, t), uvec4(value));
}

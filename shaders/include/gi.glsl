// Voxel cone tracing (Crassin, Neyret, Sainz, Green and Eisemann, "Interactive Indirect
// Illumination Using Voxel Cone Tracing", 2011) over one radiance volume fitted to the scene
// (render::gi): RGBA16F, rgb = outgoing direct radiance x opacity (premultiplied), a = opacity,
// isotropic mips (gi_mip.comp) or six directional chains (gi_mip_aniso.comp; the includer
// declares them as gi_aniso_px, _nx, _py, _ny, _pz, _nz under WITH_GI_ANISO). Included by
// gi_trace.comp, whose image the lighting pass reads.
// Under WITH_GI_CLIPMAP the volume is a clipmap (render::gi::clipmap): gi_volume holds the
// levels stacked along z (level l from z = l * res) and the includer declares the block `clip`
// (corner[l]: level l's corner relative to the camera, w its voxel size); positions and
// distances are in level-0 voxels, and each sample reads the finest level that holds it (Panteleev, "Practical Real-Time Voxel-Based
// Global Illumination for Current GPUs", GTC 2014).
#ifndef GI_GLSL
#define GI_GLSL

// Mirrors render::gi::GiTracePush (std430 push block, 96 bytes).
struct GiTrace {
    vec4 origin;  // xyz: volume corner relative to the camera; w: voxel size (world units)
    vec4 dims;    // xyz: voxels per axis; w: mip levels
    vec4 cone;    // x: diffuse cone count, y: tan(diffuse half-angle), z: step (x cone diameter), w: max distance (voxels)
    vec4 bias;    // x: cone offset (voxels), y: normal offset (voxels), z: strength, w: flags (1 AO, 2 specular)
    vec4 extra;   // x: AO distance (voxels)
    vec4 pad;     // x: trace scale (1 full, 2 half resolution), y: 1 = cones turned per frame (temporal), w: clipmap levels
};

// Cone directions: rings around the normal, the same table as settings::gi::cone_rings.
// Returns the tangent-space direction (z = normal) and the unnormalised weight (cos polar).
vec4 gi_cone_dir(uint i, uint count) {
    // (ring size, polar degrees) x 3 rings per count.
    uint n0 = 1u, n1 = 0u, n2 = 0u;
    float a1 = 0.0, a2 = 0.0;
    if (count == 5u) { n1 = 4u; a1 = 50.0; }
    else if (count == 6u) { n1 = 5u; a1 = 55.0; }
    else if (count == 9u) { n1 = 8u; a1 = 50.0; }
    else if (count >= 16u) { n1 = 5u; a1 = 30.0; n2 = 10u; a2 = 62.0; }
    uint ring = 0u, k = i, n = n0;
    float polar = 0.0;
    if (i >= n0 && i < n0 + n1) { ring = 1u; k = i - n0; n = n1; polar = a1; }
    else if (i >= n0 + n1) { ring = 2u; k = i - n0 - n1; n = n2; polar = a2; }
    float t = radians(polar);
    float phi = (float(k) + 0.5 * float(ring % 2u)) * 6.2831853 / float(max(n, 1u));
    return vec4(sin(t) * cos(phi), sin(t) * sin(phi), cos(t), cos(t));
}

// The volume at `uvw` and mip `lod` as seen by a cone travelling along `dir`. Anisotropic
// mips (Crassin et al. 2011, 5.2): the three directional chains facing the cone, weighted by
// dir^2 (which sums to 1); chain level 0 is the volume's mip 1, so below lod 1 the isotropic
// mip 0 is blended in.
vec4 gi_sample(sampler3D vol, vec3 uvw, float lod, vec3 dir) {
#ifndef WITH_GI_ANISO
    return textureLod(vol, uvw, lod);
#else
    vec3 w = dir * dir;
    float al = max(lod - 1.0, 0.0);
    vec4 a = w.x * (dir.x >= 0.0 ? textureLod(gi_aniso_px, uvw, al) : textureLod(gi_aniso_nx, uvw, al))
           + w.y * (dir.y >= 0.0 ? textureLod(gi_aniso_py, uvw, al) : textureLod(gi_aniso_ny, uvw, al))
           + w.z * (dir.z >= 0.0 ? textureLod(gi_aniso_pz, uvw, al) : textureLod(gi_aniso_nz, uvw, al));
    return lod >= 1.0 ? a : mix(textureLod(vol, uvw, 0.0), a, lod);
#endif
}

#ifdef WITH_GI_CLIPMAP
// Level l of the clipmap at `local` (its voxels) and mip `lod`, in the stacked image: z is kept
// within the level's texel centres at that mip, so the filter never reads a neighbouring level.
vec4 gi_clip_level(GiTrace t, int l, vec3 local, float lod) {
    float res = t.dims.x;
    float h = 0.5 * exp2(ceil(lod));
    float z = clamp(local.z, h, res - h);
    return textureLod(gi_volume, vec3(local.xy / res, (float(l) * res + z) / (res * t.pad.w)), lod);
}

// The clipmap at `q` (level-0 voxels from level 0's corner) for a sample of diameter `diam`
// (level-0 voxels): the finest level holding the sample's footprint, at the mip of the
// diameter in that level's voxels, blended into the next level over the last four voxels
// before its edge (no seam where a cone crosses from one level to the next, and a level's
// scroll moves its edge smoothly). False beyond the coarsest level.
// The voxel size (level-0 voxels) a cone from `pos` (relative to the camera) starts from: that
// of the finest level holding it, rising smoothly to the next level's over the last four voxels
// before the level's edge (no seam where a level ends, and none moving when it scrolls).
float gi_clip_unit(GiTrace t, vec3 pos) {
    int levels = int(t.pad.w);
    float res = t.dims.x;
    for (int l = 0; l < levels; ++l) {
        vec3 local = (pos - clip.corner[l].xyz) / clip.corner[l].w;
        float edge = min(min(min(local.x, local.y), local.z), res - max(max(local.x, local.y), local.z)) - 2.0;
        if (edge < 0.0) continue;
        float rise = l + 1 < levels ? 1.0 - clamp(edge / 4.0, 0.0, 1.0) : 0.0;
        return exp2(float(l) + rise);
    }
    return exp2(float(max(levels - 1, 0)));
}

// The finest level holding a sample of diameter `diam` (level-0 voxels) at `world` (relative to
// the camera), its coordinates there and the distance (its voxels) to its edge; -1 when none does.
int gi_clip_find(GiTrace t, vec3 world, float diam, out vec3 local, out float edge) {
    int levels = int(t.pad.w);
    float res = t.dims.x;
    for (int l = 0; l < levels; ++l) {
        local = (world - clip.corner[l].xyz) / clip.corner[l].w;
        float dl = diam * clip.corner[0].w / clip.corner[l].w;
        edge = min(min(min(local.x, local.y), local.z), res - max(max(local.x, local.y), local.z)) - 0.5 * max(dl, 1.0);
        if (edge >= 0.0) return l;
    }
    return -1;
}

// The clipmap at `q` (level-0 voxels from level 0's corner) for a sample of diameter `diam`
// (level-0 voxels): the finest level holding the sample's footprint, at the mip of the
// diameter in that level's voxels, blended into the next level over the last four voxels
// before its edge (no seam where a cone crosses from one level to the next, and a level's
// scroll moves its edge smoothly). False beyond the coarsest level. The levels are one image so
// that a sample is one fetch: with one sampler per level, the switch between them made the trace
// 3.7x slower on lavapipe (its SIMD lanes run every branch).
bool gi_clip_sample(GiTrace t, vec3 q, float diam, out vec4 s) {
    int levels = int(t.pad.w);
    float res = t.dims.x;
    float max_lod = t.dims.w - 1.0;
    vec3 world = clip.corner[0].xyz + q * clip.corner[0].w;
    vec3 local;
    float edge;
    int l = gi_clip_find(t, world, diam, local, edge);
    s = vec4(0.0);
    if (l < 0) return false;
    float dl = diam * clip.corner[0].w / clip.corner[l].w;
    s = gi_clip_level(t, l, local, clamp(log2(max(dl, 1.0)), 0.0, max_lod));
    float w = l + 1 < levels ? clamp(edge / 4.0, 0.0, 1.0) : 1.0;
    if (w < 1.0) {
        vec3 next = (world - clip.corner[l + 1].xyz) / clip.corner[l + 1].w;
        vec4 v = gi_clip_level(t, l + 1, next, clamp(log2(max(0.5 * dl, 1.0)), 0.0, max_lod));
        s = mix(v, s, w);
    }
    return true;
}
#endif

// One cone from `p` (voxel units) along `dir`: front-to-back compositing of the premultiplied
// samples, the mip from the cone diameter, opacity corrected for the step length. Returns the
// gathered radiance (rgb) and opacity (a); `occ` gets the opacity within `ao_dist` voxels.
// Self-illumination: a sample `h` voxels above the surface's plane (`cos_n` = dot(dir, n), the
// apex `t.bias.y` above it) reads at most a texel of size h (trilinear support +-h), so a coarse
// texel never holds the lit surface the cone starts from.
// `unit`: the voxel size the cone starts from (1; with clipmaps that of the level holding the
// surface, in level-0 voxels, `gi_clip_unit`): offsets, the smallest sample and step scale by it.
vec4 gi_cone(sampler3D vol, GiTrace t, vec3 p, vec3 dir, float cos_n, float tan_half, float max_dist, float ao_dist, float unit, out float occ) {
    vec3 inv_dims = 1.0 / t.dims.xyz;
    float max_lod = t.dims.w - 1.0;
    vec3 c = vec3(0.0);
    float a = 0.0;
    occ = 0.0;
    float d = t.bias.x * unit;
    for (int it = 0; it < 256 && d < max_dist && a < 0.97; ++it) {
        float h = t.bias.y * unit + d * max(cos_n, 0.0);
        float diam = max(unit, min(2.0 * tan_half * d, 0.5 * h));
        vec3 q = p + dir * d;
#ifdef WITH_GI_CLIPMAP
        vec4 s;
        if (!gi_clip_sample(t, q, diam, s)) break;
#else
        // Outside the volume there is nothing (the sampler's border is transparent black; a
        // clamped edge would smear the boundary's lit surfaces outwards).
        if (any(lessThan(q, vec3(0.0))) || any(greaterThan(q, t.dims.xyz))) break;
        float lod = min(log2(diam), max_lod);
        vec4 s = gi_sample(vol, q * inv_dims, lod, dir);
#endif
        float step_len = max(diam * t.cone.z, 0.5 * unit);
        // The sample covers `diam`; a step of step_len sees (step_len / diam) of it.
        float k = step_len / diam;
        float sa = 1.0 - pow(clamp(1.0 - s.a, 0.0, 1.0), k);
        vec3 srgb = s.a > 1e-4 ? s.rgb * (sa / s.a) : vec3(0.0);
        c += (1.0 - a) * srgb;
        a += (1.0 - a) * sa;
        if (d < ao_dist) occ += (1.0 - occ) * sa / (1.0 + 0.1 * d);
        d += step_len;
    }
    return vec4(c, a);
}

// Orthonormal basis around n (Frisvad / Duff et al. 2017).
mat3 gi_basis(vec3 n) {
    float s = n.z >= 0.0 ? 1.0 : -1.0;
    float a = -1.0 / (s + n.z);
    float b = n.x * n.y * a;
    vec3 t = vec3(1.0 + s * n.x * n.x * a, s * b, -s * n.x);
    vec3 bt = vec3(b, s + n.y * n.y * a, -n.y);
    return mat3(t, bt, n);
}

// Indirect diffuse irradiance term (rgb: the cosine-weighted mean of the cones' radiance, so a
// Lambertian surface reflects albedo x rgb) and the cone-traced visibility (a: 1 = open). The
// cone set is turned by `turn` radians about the normal (0: the fixed set).
float gi_unit(GiTrace t, vec3 pos) {
#ifdef WITH_GI_CLIPMAP
    return gi_clip_unit(t, pos);
#else
    return 1.0;
#endif
}

vec4 gi_diffuse(sampler3D vol, GiTrace t, vec3 pos, vec3 n, float turn) {
    float unit = gi_unit(t, pos);
    vec3 p = (pos - t.origin.xyz) / t.origin.w + n * t.bias.y * unit;
    uint count = uint(t.cone.x);
    mat3 tbn = gi_basis(n);
    mat2 spin = mat2(cos(turn), sin(turn), -sin(turn), cos(turn));
    vec3 sum = vec3(0.0);
    float wsum = 0.0, vis = 0.0;
    for (uint i = 0u; i < count; ++i) {
        vec4 cd = gi_cone_dir(i, count);
        cd.xy = spin * cd.xy;
        float occ;
        vec4 r = gi_cone(vol, t, p, normalize(tbn * cd.xyz), cd.z, t.cone.y, t.cone.w, t.extra.x, unit, occ);
        sum += cd.w * r.rgb;
        vis += cd.w * (1.0 - occ);
        wsum += cd.w;
    }
    return vec4(sum, vis) / max(wsum, 1e-6);
}

// One specular cone along the reflection of the view vector; `tan_half` from the shininess or
// roughness.
vec3 gi_specular(sampler3D vol, GiTrace t, vec3 pos, vec3 n, vec3 v, float tan_half) {
    float unit = gi_unit(t, pos);
    vec3 p = (pos - t.origin.xyz) / t.origin.w + n * t.bias.y * unit;
    float occ;
    vec3 r = reflect(-v, n);
    return gi_cone(vol, t, p, r, dot(r, n), tan_half, t.cone.w, 0.0, unit, occ).rgb;
}

#endif

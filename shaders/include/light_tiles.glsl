// Tiled light culling, shared by light_cull.comp (writes) and the lighting pass (reads).
// The tile image is R32_UINT, one 16x16 block of texels per 16x16 pixel tile: texel 0 of a
// block holds the tile's light count (TILE_OVERFLOW: more than TILE_CAPACITY lights touch
// the tile, so the lighting pass loops over every light there), texels 1.. the light indices
// in ascending order (row-major inside the block).
#ifndef LIGHT_TILES_GLSL
#define LIGHT_TILES_GLSL

#define TILE_SIZE 16
#define TILE_CAPACITY 255u
#define TILE_OVERFLOW 0xffffffffu

// Smooth window that takes a point/spot light to exactly zero at its range r (Karis 2013,
// "Real Shading in Unreal Engine 4": saturate(1 - (d/r)^4)^2), applied with or without
// culling so that culling at r is exact. r < 0: unbounded (directional lights, no falloff).
float range_window(float d, float r) {
    if (r < 0.0) return 1.0;
    float x = d / max(r, 1e-20);
    float x2 = x * x;
    float w = clamp(1.0 - x2 * x2, 0.0, 1.0);
    return w * w;
}

ivec2 tile_texel(ivec2 tile_origin, uint slot) {
    return tile_origin + ivec2(int(slot % uint(TILE_SIZE)), int(slot / uint(TILE_SIZE)));
}

#endif

// Mirror of src/gpu_types.rs (Rust is the source of truth; a test checks the offsets).
#ifndef GPU_TYPES_GLSL
#define GPU_TYPES_GLSL

struct FrameConstants {
    mat4 view_proj;
    mat4 inv_view_proj;
    mat4 view;
    vec4 viewport;
    vec4 ambient;
    vec4 background;
    vec4 camera;
    uvec4 counts;
    vec4 fog;
    vec4 fog_rim;
};

#define LIGHT_DIRECTIONAL 0u
#define LIGHT_POINT 1u
#define LIGHT_SPOT 2u

struct GpuLight {
    vec4 position;
    vec4 direction;
    vec4 ambient;
    vec4 diffuse;
    vec4 specular;
    vec4 attenuation;
};

struct GpuInstance {
    mat4 model;
    mat4 normal;
    mat4 prev_model;  // the previous frame's model matrix relative to this frame's eye
};

#define MAP_BASE_COLOR 1u
#define MAP_NORMAL 2u
#define MAP_METALLIC_ROUGHNESS 4u
#define MAP_SPECULAR 8u
#define MAP_EMISSIVE 16u
#define MAP_OCCLUSION 32u
#define MAP_HEIGHT 64u

#define ALPHA_OPAQUE 0u
#define ALPHA_MASK 1u
#define ALPHA_BLEND 2u

struct GpuMaterial {
    vec4 base_color;
    vec4 emissive;
    vec4 ambient;
    vec4 diffuse;
    vec4 specular;
    vec4 pbr;
    vec4 extra;
    uvec4 flags;
};

struct ShadowConstants {
    mat4 light_view_proj;
    vec4 camera_offset;
    vec4 params;
    vec4 texel;
    mat4 cascade_view_proj[3];
    vec4 splits;
    vec4 cascade_texel;
    vec4 cascade;
    mat4 spot_view_proj[4];
    vec4 spot_lights;
    vec4 spot_texel;
    vec4 spot;
};

struct ShadowPush {
    mat4 light_view_proj;
    uint instance;
    uint _pad0;
    uint _pad1;
    uint _pad2;
};

struct SsaoConstants {
    vec4 kernel[32];
    vec4 params;
    vec4 blur;
};

struct FxaaPush {
    vec4 params;
    vec4 texel;
};

struct DrawPush {
    uint instance;
    uint material;
    uint _pad0;
    uint _pad1;
    vec4 parallax;
};

struct TonemapPush {
    vec4 params;
    uvec4 mode;
    vec4 post;
};

struct DebugPush {
    uvec4 mode;
    vec4 params;
};

struct VoxelizePush {
    vec4 origin;
    vec4 voxel_size;
    uvec4 dims;
    vec4 base_color;
    uvec4 flags;
};

struct BloomPush {
    vec4 params;
    vec4 weights;
};

struct ExposurePush {
    vec4 params;
    uvec4 flags;
};

struct ShadowPreviewPush {
    uvec4 counts;
};

struct SkyPush {
    vec4 sun_dir;
    vec4 sun_color;
    vec4 params;
};
struct TaaPush {
    mat4 reproject;
    vec4 reproject_eye;
    vec4 jitter;
    vec4 params;
};
struct IblPush {
    vec4 params;
};
struct VolumePush {
    vec4 origin;
    vec4 voxel_size;
    uvec4 dims;
    vec4 params;
    vec4 iso_color;
    uvec4 clip_box;
    vec4 window_axes;
    vec4 clip_plane;
};
// The volume build shaders' push block: the part of the volume one dispatch rebuilds (see
// src/gpu_types.rs VolumeBuildPush).
struct VolumeBuildPush {
    uvec4 dims;
    vec4 params;
    ivec4 lo;
    ivec4 hi;
    uvec4 lists;
    uvec4 local;
};
// Voxel faces into one shadow-atlas cell: the cell's matrix and the volume placement relative
// to the shadow origin (params.z: face-list capacity, as VolumePush).
struct VoxelShadowPush {
    mat4 light_view_proj;
    vec4 origin;
    vec4 voxel_size;
    vec4 params;
    vec4 axes;
};
#define VOLUME_SCALAR 1u
#define VOLUME_SHOW_NORMALS 2u
#define VOLUME_SHADING 4u
#define VOLUME_PREINTEGRATED 8u
#define VOLUME_CLIP_PLANE 16u
#define VOLUME_BRICKED 32u
#define VOLUME_MIRRORED 64u
#define VOLUME_QUAT_SHIFT 12u
#define VOLUME_MODE_SHIFT 8u
#define VOLUME_MODE_COMPOSITE 0u
#define VOLUME_MODE_MIP 1u
#define VOLUME_MODE_MINIP 2u
#define VOLUME_MODE_AVERAGE 3u

struct GpuPoint {
    vec3 position;
    uint color;
    vec4 normal;
};

#define POINT_SCREEN 0u
#define POINT_WORLD 1u
struct PointPush {
    vec4 origin;
    vec4 proj;
    uvec4 params;
};

struct PointShadowPush {
    mat4 light_view_proj;
    vec4 origin;
    uvec4 params;
};

// Meshed terrain (src/gpu_types.rs TerrainChunkGpu, TerrainCullPush, TerrainDrawPush).
struct TerrainChunkGpu {
    ivec4 min;
    uint counts[8];
};
struct TerrainCullPush {
    vec4 planes[5];
    ivec4 eye;
    vec4 frac;
    uvec4 params;
};
struct TerrainDrawPush {
    ivec4 eye;
    vec4 frac;
};
struct TerrainShadowPush {
    mat4 light_view_proj;
    ivec4 eye;
    vec4 frac;
};

#endif

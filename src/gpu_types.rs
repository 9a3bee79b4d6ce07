//! Every `#[repr(C)]` struct shared with GLSL (mirrored in `shaders/include/gpu_types.glsl`).
//! Rust is the source of truth: explicit padding, no vec3 in buffers, a size assert per struct;
//! a test compares these offsets with the ones reflected from the compiled shaders.
#![deny(unsafe_code)]
use bytemuck::{Pod, Zeroable};

/// Per-frame constants (uniform buffer). All positions are camera-relative.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct FrameConstants {
    /// projection × view rotation (camera at the origin).
    pub view_proj: [[f32; 4]; 4],
    pub inv_view_proj: [[f32; 4]; 4],
    /// Rotation-only view matrix.
    pub view: [[f32; 4]; 4],
    /// (width, height, 1/width, 1/height) of the output.
    pub viewport: [f32; 4],
    /// Scene ambient colour (rgb), w: unused.
    pub ambient: [f32; 4],
    /// Background / sky colour (rgb), w: unused.
    pub background: [f32; 4],
    /// x: near plane, y: exposure, z: gamma, w: time in seconds.
    pub camera: [f32; 4],
    /// x: light count, y: shading (0 Blinn-Phong, 1 Phong, 2 unlit, 3 PBR), z: debug view, w: frame index.
    pub counts: [u32; 4],
    /// Distance fog: rgb colour, w: density (0 = off).
    pub fog: [f32; 4],
    /// x: fog exponent, y: rim multiplier (0 = off), z: rim start, w: rim end.
    pub fog_rim: [f32; 4],
}
const _: () = assert!(std::mem::size_of::<FrameConstants>() == 304);

pub const LIGHT_DIRECTIONAL: u32 = 0;
pub const LIGHT_POINT: u32 = 1;
pub const LIGHT_SPOT: u32 = 2;

/// One light (storage buffer array).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct GpuLight {
    /// xyz: camera-relative position (point/spot), w: kind.
    pub position: [f32; 4],
    /// xyz: direction the light travels (directional/spot), w: intensity.
    pub direction: [f32; 4],
    /// rgb: ambient colour, w: range where the windowed attenuation reaches 0 (-1: unbounded).
    pub ambient: [f32; 4],
    pub diffuse: [f32; 4],
    pub specular: [f32; 4],
    /// x: linear, y: quadratic attenuation, z: cos(inner cone), w: cos(outer cone).
    pub attenuation: [f32; 4],
}
const _: () = assert!(std::mem::size_of::<GpuLight>() == 96);

/// One drawn instance (storage buffer array): camera-relative model and normal matrices, and
/// the model matrix of the previous frame relative to this frame's eye (TAA's per-object
/// motion; equal to `model` for an instance that did not move or has no previous frame).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct GpuInstance {
    pub model: [[f32; 4]; 4],
    pub normal: [[f32; 4]; 4],
    pub prev_model: [[f32; 4]; 4],
}
const _: () = assert!(std::mem::size_of::<GpuInstance>() == 192);

pub const MAP_BASE_COLOR: u32 = 1;
pub const MAP_NORMAL: u32 = 2;
pub const MAP_METALLIC_ROUGHNESS: u32 = 4;
pub const MAP_SPECULAR: u32 = 8;
pub const MAP_EMISSIVE: u32 = 16;
pub const MAP_OCCLUSION: u32 = 32;
pub const MAP_HEIGHT: u32 = 64;

pub const ALPHA_OPAQUE: u32 = 0;
pub const ALPHA_MASK: u32 = 1;
pub const ALPHA_BLEND: u32 = 2;

/// One material (storage buffer array): glTF metallic-roughness and Blinn-Phong parameters.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct GpuMaterial {
    pub base_color: [f32; 4],
    /// rgb × emissive strength, w: unused.
    pub emissive: [f32; 4],
    pub ambient: [f32; 4],
    pub diffuse: [f32; 4],
    /// rgb specular colour, w: shininess.
    pub specular: [f32; 4],
    /// x: metallic, y: roughness, z: normal scale, w: occlusion strength.
    pub pbr: [f32; 4],
    /// x: alpha cutoff, y: height scale, z, w: unused.
    pub extra: [f32; 4],
    /// x: MAP_* bits, y: ALPHA_* mode, z: double sided, w: unused.
    pub flags: [u32; 4],
}
const _: () = assert!(std::mem::size_of::<GpuMaterial>() == 128);

/// Shadow and ambient-occlusion constants of the lighting pass (uniform buffer).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct ShadowConstants {
    /// Light view-projection of the shadow map, applied to positions relative to `origin`.
    pub light_view_proj: [[f32; 4]; 4],
    /// xyz: camera position minus the shadow origin (f64 difference), w: index of the light
    /// with the directional map (-1: none).
    pub camera_offset: [f32; 4],
    /// x: strength (fraction of light removed), y: PCF radius in texels, z: randomise (0/1),
    /// w: normal offset in world units.
    pub params: [f32; 4],
    /// x, y: 1/shadow-map size, z: AO strength exponent, w: unused.
    pub texel: [f32; 4],
    /// Cascades 1..3 (cascade 0 uses `light_view_proj`), side by side in the atlas.
    pub cascade_view_proj: [[[f32; 4]; 4]; 3],
    /// Far view depth of each cascade.
    pub splits: [f32; 4],
    /// World size of a texel per cascade (the normal offset).
    pub cascade_texel: [f32; 4],
    /// x: cascade count (1: the single static map, 0: no directional shadow), y: blend
    /// fraction of each cascade's depth range, z: cells in the atlas, w: unused.
    pub cascade: [f32; 4],
    /// Perspective shadow projection of each shadowed spot light.
    pub spot_view_proj: [[[f32; 4]; 4]; 4],
    /// Light index of each shadowed spot light (-1: none).
    pub spot_lights: [f32; 4],
    /// World texel size per unit of distance from each spot light (normal offset).
    pub spot_texel: [f32; 4],
    /// x: shadowed spot lights, y: atlas cell of the first one, z, w: unused.
    pub spot: [f32; 4],
}
const _: () = assert!(std::mem::size_of::<ShadowConstants>() == 656);

/// Push constants of the shadow pass (one draw).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct ShadowPush {
    pub light_view_proj: [[f32; 4]; 4],
    pub instance: u32,
    pub _pad: [u32; 3],
}
const _: () = assert!(std::mem::size_of::<ShadowPush>() == 80);

/// SSAO kernel and parameters (uniform buffer).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct SsaoConstants {
    /// Hemisphere samples (tangent space, z up), denser near the centre; w unused.
    pub kernel: [[f32; 4]; 32],
    /// x: radius (world units), y: bias, z: strength exponent, w: sample count.
    pub params: [f32; 4],
    /// x: blur radius in texels, y: output scale (1 full, 0.5 half), z, w: unused.
    pub blur: [f32; 4],
}
const _: () = assert!(std::mem::size_of::<SsaoConstants>() == 544);

/// Push constants of the FXAA pass.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct FxaaPush {
    /// x: subpixel amount, y: edge threshold, z: minimum edge threshold, w: show edges (0/1).
    pub params: [f32; 4],
    /// x, y: 1/width, 1/height; z, w: unused.
    pub texel: [f32; 4],
}
const _: () = assert!(std::mem::size_of::<FxaaPush>() == 32);

/// Push constants of the G-buffer pass (one draw).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct DrawPush {
    pub instance: u32,
    pub material: u32,
    pub _pad: [u32; 2],
    /// Parallax mapping: x: height-scale multiplier (0 = off), y: min steps, z: max steps,
    /// w: refinement (binary search) steps.
    pub parallax: [f32; 4],
}
const _: () = assert!(std::mem::size_of::<DrawPush>() == 32);

/// Push constants of the tonemap pass.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct TonemapPush {
    /// x: exposure, y: gamma, z: contrast, w: brightness.
    pub params: [f32; 4],
    /// x: operator (0 Reinhard, 1 Uncharted2, 2 ACES, 3 none), y: LUT on (0/1), z: output curve
    /// (0 sRGB with the gamma adjustment, 1 pure power 1/gamma), w: unused.
    pub mode: [u32; 4],
    /// x: bloom strength, y..w: unused.
    pub post: [f32; 4],
}
const _: () = assert!(std::mem::size_of::<TonemapPush>() == 48);

/// Push constants of the debug (xray) view.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct DebugPush {
    /// x: channel (see `DebugChannel`), y..w: unused.
    pub mode: [u32; 4],
    /// x: near plane, y: depth display scale, z, w: unused.
    pub params: [f32; 4],
}
const _: () = assert!(std::mem::size_of::<DebugPush>() == 32);

/// One vertex of the GPU voxelizer's input (vertex buffer): world position and uv.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct VoxelizeVertex {
    pub position: [f32; 3],
    pub uv: [f32; 2],
}
const _: () = assert!(std::mem::size_of::<VoxelizeVertex>() == 20);

/// Push constants of the GPU voxelizer (one mesh draw). The grid mapping is the CPU
/// voxelizer's `GridMapping`: `grid = (world - origin) / voxel_size`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct VoxelizePush {
    /// xyz: grid origin (world), w: box inflation in voxels (conservative epsilon).
    pub origin: [f32; 4],
    /// xyz: voxel size (world), w: unused.
    pub voxel_size: [f32; 4],
    /// xyz: grid dimensions, w: side of the square render area (max of xyz).
    pub dims: [u32; 4],
    /// Linear base-colour factor (multiplies the texture).
    pub base_color: [f32; 4],
    /// x: 1 when the base-colour texture is bound, y..w: unused.
    pub flags: [u32; 4],
}
const _: () = assert!(std::mem::size_of::<VoxelizePush>() == 80);

/// Push constants of the bloom bright pass and blur passes.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct BloomPush {
    /// Bright pass: x threshold, y max value, z downsample factor, w unused.
    /// Blur: x, y direction (texels), z max value, w unused.
    pub params: [f32; 4],
    /// rgb: colour weight of the threshold luminance, w: unused.
    pub weights: [f32; 4],
}
const _: () = assert!(std::mem::size_of::<BloomPush>() == 32);

/// Push constants of the auto-exposure reduction and adaptation passes.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct ExposurePush {
    /// x: key (middle grey), y: min exposure, z: max exposure, w: adaptation factor (0..1).
    pub params: [f32; 4],
    /// x: reset (1: take the target directly), y, z: partial image size, w: unused.
    pub flags: [u32; 4],
}
const _: () = assert!(std::mem::size_of::<ExposurePush>() == 32);

/// Push constants of the shadow-map preview passes (`passes::shadow_preview`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct ShadowPreviewPush {
    /// x: cells in the atlas, y: a cell's side in texels, z: a preview tile's side, w: tiles.
    pub counts: [u32; 4],
}
const _: () = assert!(std::mem::size_of::<ShadowPreviewPush>() == 16);

/// Push constants of the sky pass.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct SkyPush {
    /// xyz: direction towards the sun (camera space = world rotation), w: cos of the disc radius.
    pub sun_dir: [f32; 4],
    /// rgb: sun disc radiance, w: 1 when there is a sun.
    pub sun_color: [f32; 4],
    /// x: texture intensity, y: texture rotation about +Y (radians), z, w: unused.
    pub params: [f32; 4],
}
const _: () = assert!(std::mem::size_of::<SkyPush>() == 48);

/// Push constants of the IBL passes and of the lighting pass's `WITH_IBL` variant.
/// ibl_specular: x roughness, y samples, z source side, w source mips. ibl_sh: x mip read, y its
/// side. ibl_brdf_lut: x samples. lighting: x specular scale, y diffuse scale, z the specular
/// map's last mip (roughness 1), w unused.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct IblPush {
    pub params: [f32; 4],
}
const _: () = assert!(std::mem::size_of::<IblPush>() == 16);

/// Push constants of the TAA resolve (`taa.comp`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct TaaPush {
    /// The previous frame's unjittered view-projection x translation(eye now - eye before):
    /// takes this frame's camera-relative positions to the last frame's clip space.
    pub reproject: [[f32; 4]; 4],
    /// xyz: eye now - eye before (camera-relative offset between the frames), w unused.
    pub reproject_eye: [f32; 4],
    /// xy: this frame's jitter in uv units, z: 1 = clamp the history to the neighbourhood.
    pub jitter: [f32; 4],
    /// x: current-frame blend weight, y: sharpen, z: depth tolerance, w: 1 when a history exists.
    pub params: [f32; 4],
}
const _: () = assert!(std::mem::size_of::<TaaPush>() == 112);
/// Push constants of the voxel passes (volume_march, volume_accum, voxel_raster, voxel_faces,
/// volume_occupancy). Volume space: voxel `v` covers `[v, v+1]`; world (camera-relative) =
/// `origin + R * (v * voxel_size)` with `R` the world-from-volume axes (`set_axes`; the origin
/// is subtracted from the camera in f64 on the CPU). 128 bytes: the most push constants every
/// device has (lavapipe's limit), hence the packed clip box and rotation.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct VolumePush {
    /// xyz: camera-relative world position of the volume's corner (voxel 0,0,0), w: index of
    /// the main directional light in the light buffer (shading), -1 for none.
    pub origin: [f32; 4],
    /// xyz: voxel size (world units), w: cube scale.
    pub voxel_size: [f32; 4],
    /// xyz: dimensions in voxels, w: flags (VOLUME_SCALAR, VOLUME_SHOW_NORMALS, VOLUME_SHADING,
    /// VOLUME_PREINTEGRATED, VOLUME_CLIP_PLANE) | scalar mode << VOLUME_MODE_SHIFT.
    pub dims: [u32; 4],
    /// x: iso value, y: accumulate step (voxels), z: max steps, w: max opacity per voxel.
    pub params: [f32; 4],
    /// rgb: albedo of iso surfaces / cubes of a scalar volume (the transfer function at the
    /// iso value), a: data value below which the transfer function is transparent (empty-space
    /// skipping; -1: nothing is).
    pub iso_color: [f32; 4],
    /// xyz: the clip box along the volume's x, y, z (volume-normalised 0..1) as two unorm16
    /// each (low half: min, high half: max; `set_clip_box`), w: f32 bits of the third stored
    /// component of the rotation quaternion (`set_axes`).
    pub clip_box: [u32; 4],
    /// x, y: data values at the window's low and high ends; z, w: the first two stored
    /// components of the rotation quaternion (`set_axes`).
    pub window_axes: [f32; 4],
    /// Clip plane (with VOLUME_CLIP_PLANE): normal xyz and offset w in volume-normalised
    /// coordinates; points with dot(n, p) >= w are kept.
    pub clip_plane: [f32; 4],
}

impl VolumePush {
    /// Packs the clip box (volume-normalised, clamped to 0..1) into `clip_box.xyz`.
    pub fn set_clip_box(&mut self, lo: [f32; 3], hi: [f32; 3]) {
        let u = |x: f32| (x.clamp(0.0, 1.0) * 65535.0).round() as u32;
        for k in 0..3 {
            self.clip_box[k] = u(lo[k]) | (u(hi[k]) << 16);
        }
    }

    /// The world-from-volume axes `r` (orthonormal columns, as `SceneVolume::rotation`; a
    /// mirror, determinant -1, too): as a unit quaternion of `r` (with its z column negated when
    /// mirrored: VOLUME_MIRRORED) stored as its three smallest components, the largest (made
    /// positive) rebuilt from the unit length, its index in `dims.w >> VOLUME_QUAT_SHIFT`.
    /// Call after the flags are set (it adds to them). volume_axes.glsl decodes it.
    pub fn set_axes(&mut self, r: glam::Mat3) {
        let mirrored = r.determinant() < 0.0;
        let m = if mirrored { glam::Mat3::from_cols(r.x_axis, r.y_axis, -r.z_axis) } else { r };
        let q = glam::Quat::from_mat3(&m).normalize().to_array();
        let k = (0..4).max_by(|&a, &b| q[a].abs().total_cmp(&q[b].abs())).unwrap_or(3);
        let sign = if q[k] < 0.0 { -1.0 } else { 1.0 };
        let rest: Vec<f32> = (0..4).filter(|&i| i != k).map(|i| q[i] * sign).collect();
        self.window_axes[2] = rest[0];
        self.window_axes[3] = rest[1];
        self.clip_box[3] = rest[2].to_bits();
        self.dims[3] = (self.dims[3] & !(3 << VOLUME_QUAT_SHIFT) & !VOLUME_MIRRORED) | ((k as u32) << VOLUME_QUAT_SHIFT) | if mirrored { VOLUME_MIRRORED } else { 0 };
    }

    /// The axes `set_axes` stored, in one vec4: the three stored quaternion components and
    /// (index of the rebuilt one + 4 when mirrored) as a float (volume_axes.glsl quat_axes).
    pub fn packed_axes(&self) -> [f32; 4] {
        let k = (self.dims[3] >> VOLUME_QUAT_SHIFT) & 3;
        let m = if self.dims[3] & VOLUME_MIRRORED != 0 { 4 } else { 0 };
        [self.window_axes[2], self.window_axes[3], f32::from_bits(self.clip_box[3]), (k + m) as f32]
    }

    /// The axes `set_axes` stored (as the shaders decode them).
    pub fn axes(&self) -> glam::Mat3 {
        let s = [self.window_axes[2], self.window_axes[3], f32::from_bits(self.clip_box[3])];
        let big = (1.0 - s.iter().map(|x| x * x).sum::<f32>()).max(0.0).sqrt();
        let k = ((self.dims[3] >> VOLUME_QUAT_SHIFT) & 3) as usize;
        let mut q = [0.0f32; 4];
        let mut it = s.iter();
        for (i, c) in q.iter_mut().enumerate() {
            *c = if i == k { big } else { *it.next().unwrap_or(&0.0) };
        }
        let m = glam::Mat3::from_quat(glam::Quat::from_array(q));
        if self.dims[3] & VOLUME_MIRRORED != 0 {
            glam::Mat3::from_cols(m.x_axis, m.y_axis, -m.z_axis)
        } else {
            m
        }
    }
}

/// Push block of `voxel_shadow.{vert,geom}`: one shadow-atlas cell's matrix and the volume's
/// placement relative to the shadow origin (`params.z`: face-list capacity, as `VolumePush`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct VoxelShadowPush {
    pub light_view_proj: [[f32; 4]; 4],
    pub origin: [f32; 4],
    pub voxel_size: [f32; 4],
    pub params: [f32; 4],
    /// The volume's axes as `VolumePush::packed_axes`.
    pub axes: [f32; 4],
}
const _: () = assert!(std::mem::size_of::<VolumePush>() == 128);

/// Push block of the volume build shaders (`volume_occupancy`, `volume_occupancy_coarse`,
/// `voxel_faces`): the part of the volume one dispatch rebuilds, so a streamed volume rebuilds
/// only what changed.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct VolumeBuildPush {
    /// xyz: the volume's dimensions in voxels, w: flags (VOLUME_SCALAR), as `VolumePush::dims`.
    pub dims: [u32; 4],
    /// x: iso value (scalar volumes), as `VolumePush::params`; w: the chunk's side (faces: its
    /// core and shell lists, 0 for one list; occupancy: with OCCUPANCY_ADD).
    pub params: [f32; 4],
    /// xyz: first cell of the region (voxels for faces, bricks / coarse cells for occupancy);
    /// w (faces): capacity of the shell list.
    pub lo: [i32; 4],
    /// xyz: end of the region (exclusive, clamped to the volume); w (faces): what to emit,
    /// FACES_CORE / FACES_SHELL of the chunk in the box, or FACES_SHELL_ONLY (its shell voxels
    /// by index: lo 0, hi [16, 16, shell voxels / 256 rounded up]); w (occupancy): 0 or
    /// OCCUPANCY_ADD.
    pub hi: [i32; 4],
    /// Faces: x / y: draw commands counting the core / shell faces, z / w: first face of each
    /// list (a whole-volume build uses one list: x == y, z == w).
    pub lists: [u32; 4],
    /// xyz: the chunk's corner (faces: subtracted from every stored position, the draw adds it
    /// back as its firstInstance; occupancy: with OCCUPANCY_ADD), w (faces): capacity of the
    /// core list.
    pub local: [u32; 4],
}
const _: () = assert!(std::mem::size_of::<VolumeBuildPush>() == 96);

/// Face-build emit modes (`VolumeBuildPush::hi[3]`).
pub const FACES_CORE: i32 = 1;
pub const FACES_SHELL: i32 = 2;
pub const FACES_SHELL_ONLY: i32 = 4 | FACES_SHELL;
/// Occupancy mode (`hi[3]`): count only the chunk `local .. local + params[3]` and keep the
/// brick's larger value (voxels were only added, inside that chunk).
pub const OCCUPANCY_ADD: i32 = 8;

impl VolumeBuildPush {
    /// The whole volume of `v` (dims, flags, iso, face capacity in `params.z`) into one list:
    /// draw command 0, faces from 0.
    pub fn whole(v: &VolumePush) -> Self {
        let d = v.dims;
        let cap = v.params[2].max(0.0) as u32;
        Self {
            dims: d,
            params: [v.params[0], 0.0, 0.0, 0.0],
            lo: [0, 0, 0, cap as i32],
            hi: [d[0] as i32, d[1] as i32, d[2] as i32, FACES_CORE | FACES_SHELL],
            lists: [0; 4],
            local: [0, 0, 0, cap],
        }
    }

    /// The same build restricted to cells `lo .. hi` (units of the pass).
    pub fn region(&self, lo: [i32; 3], hi: [i32; 3]) -> Self {
        Self { lo: [lo[0], lo[1], lo[2], 0], hi: [hi[0], hi[1], hi[2], self.hi[3]], ..*self }
    }
}
pub const VOLUME_SCALAR: u32 = 1;
pub const VOLUME_SHOW_NORMALS: u32 = 2;
pub const VOLUME_SHADING: u32 = 4;
pub const VOLUME_PREINTEGRATED: u32 = 8;
pub const VOLUME_CLIP_PLANE: u32 = 16;
/// The volume is a brick atlas read through a page table (set 1 binding 3).
pub const VOLUME_BRICKED: u32 = 32;
/// The volume's z axis is negated after its rotation (`VolumePush::set_axes`).
pub const VOLUME_MIRRORED: u32 = 64;
/// `dims.w >> VOLUME_QUAT_SHIFT & 3`: which rotation quaternion component is rebuilt.
pub const VOLUME_QUAT_SHIFT: u32 = 12;
/// `VolumePush::dims.w >> VOLUME_MODE_SHIFT & 15`: the projection of volume_accum.
pub const VOLUME_MODE_SHIFT: u32 = 8;
pub const VOLUME_MODE_COMPOSITE: u32 = 0;
pub const VOLUME_MODE_MIP: u32 = 1;
pub const VOLUME_MODE_MINIP: u32 = 2;
pub const VOLUME_MODE_AVERAGE: u32 = 3;

/// One point of a point cloud (`point_splat.vert`), position relative to the cloud's origin.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct GpuPoint {
    pub position: [f32; 3],
    /// sRGB colour packed RGBA8 (r in the low byte).
    pub color: u32,
    /// xyz: unit normal, w: 1 when the point has one (0: shade the splat's sphere normal).
    pub normal: [f32; 4],
}
const _: () = assert!(std::mem::size_of::<GpuPoint>() == 32);

/// Push block of `point_splat.{vert,frag}`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct PointPush {
    /// xyz: camera-relative world position of the cloud's origin, w: size (pixels for screen
    /// points, world units for splats; the diameter).
    pub origin: [f32; 4],
    /// x: projection[0][0], y: projection[1][1] (pixel size of screen points), zw: unused.
    pub proj: [f32; 4],
    /// x: mode (POINT_SCREEN, POINT_WORLD), y: point count, zw: unused.
    pub params: [u32; 4],
}
const _: () = assert!(std::mem::size_of::<PointPush>() == 48);
pub const POINT_SCREEN: u32 = 0;
pub const POINT_WORLD: u32 = 1;

/// Push block of `point_shadow.{vert,frag}`: one shadow-atlas cell's matrix and the cloud's
/// placement relative to the shadow origin.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct PointShadowPush {
    pub light_view_proj: [[f32; 4]; 4],
    /// xyz: the cloud's origin relative to the shadow map's origin, w: splat diameter (world).
    pub origin: [f32; 4],
    /// x: point count, yzw: unused.
    pub params: [u32; 4],
}
const _: () = assert!(std::mem::size_of::<PointShadowPush>() == 96);

/// One chunk of the meshed terrain (`terrain_mesh`): an entry of the chunk table read by the
/// GPU cull (`terrain_cull.comp`) and the quad vertex pulling (`terrain_draw.vert`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Pod, Zeroable)]
pub struct TerrainChunkGpu {
    /// xyz: the chunk's first voxel (terrain voxels, z up), w: 1 = holds quads, 0 = empty slot.
    pub min: [i32; 4],
    /// [0]: the chunk's first quad in the quad buffer; [1..7]: quads per face (-x, +x, -y, +y,
    /// -z, +z, stored in that order from [0]); [7]: the chunk's LOD level L (its cells are 2^L
    /// voxels, `render::terrain_lod`).
    pub counts: [u32; 8],
}
const _: () = assert!(std::mem::size_of::<TerrainChunkGpu>() == 48);

/// Push constants of `terrain_cull.comp`: the view frustum in eye-relative terrain voxels.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct TerrainCullPush {
    /// Planes `n.p + d >= 0` inside (left, right, bottom, top, near), p relative to the eye.
    pub planes: [[f32; 4]; 5],
    /// xyz: the eye's voxel (floor), w unused.
    pub eye: [i32; 4],
    /// xyz: the eye's position within that voxel, w: the chunk side.
    pub frac: [f32; 4],
    /// x: chunk slots, y: 1 = skip face directions turned away from the eye per chunk.
    pub params: [u32; 4],
}
const _: () = assert!(std::mem::size_of::<TerrainCullPush>() == 128);

/// Push constants of `terrain_draw.vert`: where the eye is in terrain voxels.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct TerrainDrawPush {
    /// xyz: the eye's voxel (floor), w: 1 = tint chunks by LOD level (`TerrainLod::tint`).
    pub eye: [i32; 4],
    /// xyz: the eye's position within that voxel, w: the voxel size (world units).
    pub frac: [f32; 4],
}
const _: () = assert!(std::mem::size_of::<TerrainDrawPush>() == 32);

/// Push constants of `terrain_shadow.vert`: one atlas cell's light matrix and the shadow map's
/// origin in terrain voxels (as `TerrainDrawPush`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct TerrainShadowPush {
    pub light_view_proj: [[f32; 4]; 4],
    pub eye: [i32; 4],
    pub frac: [f32; 4],
}
const _: () = assert!(std::mem::size_of::<TerrainShadowPush>() == 96);

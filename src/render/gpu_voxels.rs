//! The scene voxel source "GPU voxelization of the scene's meshes": the voxelizer's input
//! geometry (uploaded from the scene's instances), its packed `VoxelVolume` and a matching
//! render `VolumeGpu` (RGBA16F colour, occupancy, face list) that `build_frame` refreshes inside
//! the frame's graph (voxelize_gpu, voxel_convert, volume build, publish) with no CPU readback.
//! The grid is fitted to the meshes' bounds when the source is created (cubic voxels, the CPU
//! voxelizer's `GridMapping`); meshes moved outside it later are clipped.
#![deny(unsafe_code)]
use super::passes::voxel_convert::RENDER_COLOR_FORMAT;
use super::passes::voxelize_gpu::VoxelizeGpuPass;
use super::voxel_volume::{VoxelVolume, VoxelizeGeometry};
use super::volume_gpu::{VolumeGpu, VolumeLayouts, OCCUPANCY_FORMAT};
use crate::gpu_types::VolumePush;
use crate::scene::Scene;
use crate::voxel::voxelize::GridMapping;
use crate::vk::{raw as vk, Buffer, DescriptorPool, GfxError, GfxResult, Gpu, Image, ImageInfo, MemoryLocation, Sampler, SamplerInfo};
use glam::DVec3;

pub struct GpuVoxelSource {
    pub geometry: VoxelizeGeometry,
    pub mapping: GridMapping,
    pub resolution: u32,
    pub volume: VoxelVolume,
    pub render: VolumeGpu,
    /// The render volume holds a voxelization (false until the first voxelizing frame).
    pub voxelized: bool,
    /// Hash of the instance transforms the geometry was uploaded with.
    pub scene_key: u64,
    /// The grid is a cube placed by the caller (`place`), not fitted to the meshes.
    pub placed: bool,
    _pool: DescriptorPool,
    _samplers: [Sampler; 2],
}

/// Hash of the scene's instance transforms and meshes (changes when a node moves).
pub fn scene_key(scene: &Scene) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    for i in scene.instances() {
        i.mesh.hash(&mut h);
        for v in i.world.to_cols_array() {
            v.to_bits().hash(&mut h);
        }
    }
    h.finish()
}

/// Where a GPU voxel source made now from `scene` with settings `s` would put its grid: the
/// cube in front of the main camera (`GpuVoxelSettings::camera_box`), else the grid the CPU
/// voxelizer fits to the meshes' world bounds (what `GpuVoxelSource::new` uploads and fits).
/// CPU only (the developer UI shows it before a source exists). None without meshes.
pub fn planned_mapping(scene: &Scene, s: &crate::settings::GpuVoxelSettings) -> Option<GridMapping> {
    if let Some((min, side)) = scene.main_camera().and_then(|c| s.camera_box(c)) {
        return Some(GridMapping::cube(min, side, s.resolution));
    }
    let bounds = crate::voxel::input::VoxelizeInput::bounds(&crate::voxel::input::from_scene(scene))?;
    GridMapping::fit(bounds, crate::voxel::voxelize::Resolution::Cube(s.resolution)).ok()
}

impl GpuVoxelSource {
    /// Uploads the scene's meshes and creates the volumes at `resolution` voxels along the
    /// longest side of their bounds. A resolution above `maxImageDimension3D` is an error.
    /// `cube`: (min corner, side) of a cubic grid placed by the caller (in front of the camera,
    /// `GpuVoxelSettings::camera_box`) instead of the meshes' bounds.
    pub fn new(gpu: &Gpu, pass: &VoxelizeGpuPass, scene: &Scene, resolution: u32, cube: Option<([f32; 3], f32)>, layouts: VolumeLayouts) -> GfxResult<Self> {
        let inputs = crate::voxel::input::from_scene(scene);
        let geometry = pass.upload(gpu, &inputs)?;
        let mapping = match cube {
            Some(_) => GridMapping { origin: [0.0; 3], voxel_size: [1.0; 3], dims: [resolution.max(1); 3] },
            None => geometry.mapping(resolution)?,
        };
        let dims = mapping.dims;
        let volume = VoxelVolume::new(gpu, "gpu_voxels", dims)?;
        let usage = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::SAMPLED;
        let image = Image::new(gpu, "gpu_voxels.render", ImageInfo::d3(RENDER_COLOR_FORMAT, dims, usage))?;
        let side = |s: u32| dims.map(|x| x.div_ceil(s).max(1));
        let bricks = Image::new(gpu, "gpu_voxels.bricks", ImageInfo::d3(OCCUPANCY_FORMAT, side(8), usage))?;
        let coarse = Image::new(gpu, "gpu_voxels.coarse", ImageInfo::d3(OCCUPANCY_FORMAT, side(32), usage))?;
        // A surface voxelization holds O(side^2) voxels; the face pass drops what exceeds this.
        let longest = dims.iter().copied().max().unwrap_or(1) as u64;
        let capacity = (dims.iter().map(|&d| d as u64).product::<u64>()).min(16 * longest * longest).max(64) as u32;
        let faces = Buffer::new(gpu, "gpu_voxels.faces", capacity as u64 * 8, vk::BufferUsageFlags::STORAGE_BUFFER, MemoryLocation::GpuOnly)?;
        let indirect = Buffer::with_data(
            gpu,
            "gpu_voxels.indirect",
            bytemuck::cast_slice(&[0u32, 1, 0, 0]),
            vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::INDIRECT_BUFFER,
        )?;
        let linear = Sampler::new(gpu, "gpu_voxels.sampler", SamplerInfo { wrap_u: vk::SamplerAddressMode::CLAMP_TO_EDGE, ..SamplerInfo::LINEAR_CLAMP })?;
        let nearest = Sampler::new(gpu, "gpu_voxels.occupancy.sampler", SamplerInfo::NEAREST_CLAMP)?;
        let pool = DescriptorPool::new(gpu, "gpu_voxels.pool", 3, 4)?;
        let [march_set, accum_set, raster_set] = layouts.allocate(&pool, &image, &bricks, &coarse, None, &linear, &nearest)?;
        let f = |v: [f32; 3]| DVec3::from(v.map(f64::from));
        let render = VolumeGpu {
            name: "gpu_voxels".into(),
            dims,
            origin: f(mapping.origin),
            voxel_size: f(mapping.voxel_size),
            rotation: glam::DMat3::IDENTITY,
            stream: None,
            scalar: false,
            march_set,
            accum_set,
            raster_set,
            image,
            bricks,
            coarse,
            faces,
            indirect,
            draws: super::volume_gpu::FaceDraws::ONE,
            face_capacity: capacity,
            faces_iso: 0.0,
            build_ms: Vec::new(),
        };
        if render.dims != volume.dims {
            return Err(GfxError::Invalid("gpu voxels: volume dims mismatch".into()));
        }
        let mut src = Self { geometry, mapping, resolution, volume, render, voxelized: false, scene_key: scene_key(scene), placed: cube.is_some(), _pool: pool, _samplers: [linear, nearest] };
        if let Some((min, side)) = cube {
            src.place(min, side);
        }
        Ok(src)
    }

    /// Moves a placed (cubic, `placed`) grid to the cube at `min` with side `side`: only the
    /// mapping changes, the images stay (their dims are `resolution`^3).
    pub fn place(&mut self, min: [f32; 3], side: f32) {
        self.mapping = GridMapping::cube(min, side, self.resolution);
        self.render.origin = DVec3::from(min.map(f64::from));
        self.render.voxel_size = DVec3::splat(self.mapping.voxel_size[0] as f64);
    }

    /// Replaces the voxelizer's vertices from `scene` (its nodes moved: a host-written buffer,
    /// no submit); a scene whose meshes changed is uploaded again. The grid stays.
    pub fn update_geometry(&mut self, gpu: &Gpu, pass: &VoxelizeGpuPass, scene: &Scene) -> GfxResult<()> {
        let inputs = crate::voxel::input::from_scene(scene);
        if !self.geometry.update_vertices(gpu, &inputs)? {
            self.geometry = pass.upload(gpu, &inputs)?;
        }
        self.scene_key = scene_key(scene);
        Ok(())
    }

    /// Push constants of the occupancy / face build (a colour volume, every face capacity).
    pub fn build_push(&self) -> VolumePush {
        let d = self.render.dims;
        let mut push = VolumePush { dims: [d[0], d[1], d[2], 0], ..Default::default() };
        push.params = [0.0, 0.0, self.render.face_capacity as f32, 0.0];
        push
    }
}

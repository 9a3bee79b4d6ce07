//! The scene's voxel volumes on the GPU: the voxel data as a sampled 3D image (RGBA8 sRGB colour
//! or R16 scalar), brick / coarse occupancy (R32F) and the visible-face list with its indirect
//! draw (built by the `volume_build` passes inside the first frame after an upload, and again
//! in the frame after an iso-value change), and one descriptor set (set 1) per voxel pipeline.
//! Every frame imports each volume's images and buffers into its graph (`VolumeGpu::import`):
//! images enter SHADER_READ_ONLY (builds publish them so), buffers are tracked by the executor.
//! Large scalar volumes are streamed in bricks instead (`volume_stream`): their image is the
//! brick atlas, their occupancy comes from the CPU and they have no face lists.
#![deny(unsafe_code)]
use super::passes::volume_build::VolumeBuildOutputs;
use crate::graph::{Buffer as GraphBuffer, Graph, Handle, Image as GraphImage, ImportedBuffer, ImportedImage};
use super::volume_tf::{TfParams, VolumeTf};
use crate::gpu_types::{VolumePush, VOLUME_CLIP_PLANE, VOLUME_MODE_SHIFT, VOLUME_PREINTEGRATED, VOLUME_SCALAR, VOLUME_SHADING, VOLUME_SHOW_NORMALS};
use crate::scene::transfer::TransferFunction;
use crate::settings::ScalarMode;
use crate::scene::{Scene, SceneVolume, VolumeData};
use crate::settings::VoxelRenderSettings;
use crate::vk::{raw as vk, Buffer, DescriptorPool, GfxError, GfxResult, Gpu, Image, ImageInfo, MemoryLocation, Sampler, SamplerInfo};
use super::volume_bricks::Visibility;
use super::volume_stream::{cell_maxima, needs_bricks, BrickOptions, BrickStats, BrickStream, StreamPlan};
use glam::DVec3;

pub const COLOR_VOLUME_FORMAT: vk::Format = vk::Format::R8G8B8A8_SRGB;
pub const SCALAR_VOLUME_FORMAT: vk::Format = vk::Format::R16_UNORM;
pub const OCCUPANCY_FORMAT: vk::Format = vk::Format::R32_SFLOAT;

/// Set-1 layouts of the three per-frame voxel pipelines (one set per pipeline and volume).
#[derive(Clone, Copy)]
pub struct VolumeLayouts {
    pub march: vk::DescriptorSetLayout,
    pub accum: vk::DescriptorSetLayout,
    pub raster: vk::DescriptorSetLayout,
}

impl VolumeLayouts {
    /// One volume's march / accumulate / raster sets: its colour image (filtered by `linear`)
    /// and its brick and coarse occupancy (`nearest`), at bindings 0, 1, 2 of each layout, and
    /// for the march and accumulate sets the page table of a bricked volume at binding 3 (an
    /// ordinary volume binds its coarse occupancy there: never read without VOLUME_BRICKED).
    pub fn allocate(&self, pool: &DescriptorPool, image: &Image, bricks: &Image, coarse: &Image, pages: Option<&Image>, linear: &Sampler, nearest: &Sampler) -> GfxResult<[vk::DescriptorSet; 3]> {
        let images = [(0, image.view, linear.raw), (1, bricks.view, nearest.raw), (2, coarse.view, nearest.raw), (3, pages.unwrap_or(coarse).view, nearest.raw)];
        Ok([pool.allocate_images(self.march, &images)?, pool.allocate_images(self.accum, &images)?, pool.allocate_images(self.raster, &images[..3])?])
    }
}

pub struct VolumeGpu {
    pub name: String,
    pub dims: [u32; 3],
    pub origin: DVec3,
    pub voxel_size: DVec3,
    /// World-from-volume axes (`SceneVolume::rotation`), applied about `origin`.
    pub rotation: glam::DMat3,
    pub scalar: bool,
    pub image: Image,
    pub bricks: Image,
    pub coarse: Image,
    /// (position 10:10:10, face flags) per voxel with a visible face.
    pub faces: Buffer,
    /// `VkDrawIndirectCommand`s whose vertex counts the face pass wrote (see `draws`).
    pub indirect: Buffer,
    /// Where the face lists' draw commands lie in `indirect`.
    pub draws: FaceDraws,
    pub face_capacity: u32,
    /// Iso value the face list of a scalar volume was built for.
    pub faces_iso: f32,
    pub march_set: vk::DescriptorSet,
    pub accum_set: vk::DescriptorSet,
    pub raster_set: vk::DescriptorSet,
    /// A large scalar volume streamed in bricks: `image` is then its brick atlas, `bricks` and
    /// `coarse` its occupancy from the CPU, and the face lists are not built (no cubes or voxel
    /// shadows; it is ray marched).
    pub stream: Option<BrickStream>,
    /// GPU milliseconds of the build passes.
    pub build_ms: Vec<(String, f64)>,
}

/// How a volume's indirect buffer holds the draws of its face lists: `lists` commands at the
/// start of each of `blocks` blocks of `stride` bytes. An ordinary volume has one list (one
/// block of one command); a streamed terrain one block per chunk slot with its core and shell
/// lists, whose firstInstance carries the chunk's offset (added to its list's positions).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FaceDraws {
    pub blocks: u32,
    pub lists: u32,
    pub stride: u32,
}

impl FaceDraws {
    pub const ONE: FaceDraws = FaceDraws { blocks: 1, lists: 1, stride: 16 };
}

pub struct VolumesGpu {
    pub volumes: Vec<VolumeGpu>,
    /// Volumes (index, build constants) whose occupancy and face list the next frame builds.
    pub pending_builds: Vec<(usize, VolumePush)>,
    /// The scalar volumes' transfer function (tables on the GPU), when there are volumes.
    pub tf: Option<VolumeTf>,
    _pool: Option<DescriptorPool>,
    _samplers: Vec<Sampler>,
}

/// One volume's images and buffers in this frame's graph.
#[derive(Clone)]
pub struct VolumeHandles {
    pub image: Handle<GraphImage>,
    pub bricks: Handle<GraphImage>,
    pub coarse: Handle<GraphImage>,
    pub faces: Handle<GraphBuffer>,
    pub indirect: Handle<GraphBuffer>,
    /// The page table of a bricked volume.
    pub pages: Option<Handle<GraphImage>>,
}

impl VolumeHandles {
    pub fn targets(&self) -> VolumeBuildOutputs {
        VolumeBuildOutputs { bricks: self.bricks.clone(), coarse: self.coarse.clone(), faces: self.faces.clone(), indirect: self.indirect.clone() }
    }
    /// After a build: the new versions.
    pub fn built(&mut self, o: VolumeBuildOutputs) {
        (self.bricks, self.coarse, self.faces, self.indirect) = (o.bricks, o.coarse, o.faces, o.indirect);
    }
}

fn side3(d: [u32; 3], s: u32) -> [u32; 3] {
    d.map(|x| x.div_ceil(s).max(1))
}

impl VolumesGpu {
    pub fn empty() -> Self {
        Self { volumes: Vec::new(), pending_builds: Vec::new(), tf: None, _pool: None, _samplers: Vec::new() }
    }

    /// Uploads the scene's volumes and the transfer function (`file`'s when set, see
    /// `volume_tf::effective_tf`; `generation` changes whenever the file does); large scalar
    /// volumes (or all, see `bricks`) are streamed in bricks instead.
    pub fn new(gpu: &Gpu, scene: &Scene, layouts: VolumeLayouts, s: &VoxelRenderSettings, file: Option<&TransferFunction>, generation: u64, bricks: &BrickOptions) -> GfxResult<Self> {
        if scene.volumes.is_empty() {
            return Ok(Self::empty());
        }
        let linear = Sampler::new(gpu, "volume.sampler", SamplerInfo { wrap_u: vk::SamplerAddressMode::CLAMP_TO_EDGE, ..SamplerInfo::LINEAR_CLAMP })?;
        let nearest = Sampler::new(gpu, "volume.occupancy.sampler", SamplerInfo::NEAREST_CLAMP)?;
        let pool = DescriptorPool::new(gpu, "volumes.pool", scene.volumes.len() as u32 * 3, 4)?;
        let mut volumes = Vec::new();
        let mut pending_builds = Vec::new();
        for (i, v) in scene.volumes.iter().enumerate() {
            let g = upload(gpu, v, &pool, layouts, (&linear, &nearest), s, bricks)?;
            // A bricked volume's occupancy comes from the CPU; it has no face lists.
            if g.stream.is_none() {
                pending_builds.push((i, g.build_push()));
            }
            volumes.push(g);
        }
        let tf = Some(VolumeTf::new(gpu, s, file, generation)?);
        Ok(Self { volumes, pending_builds, tf, _pool: Some(pool), _samplers: vec![linear, nearest] })
    }
}

impl VolumesGpu {
    /// Queues a rebuild (in the next frame's graph) of the face lists (cubes, voxel shadows) of
    /// scalar volumes whose iso value changed since they were built. The new lists are new
    /// buffers (sized for the new iso value); the old ones are dropped into the deletion queue,
    /// destroyed once the frames in flight that draw them have finished. Nothing waits.
    pub fn refresh_faces(&mut self, gpu: &Gpu, scene: &Scene, s: &VoxelRenderSettings) -> GfxResult<()> {
        let stale: Vec<usize> = self.volumes.iter().enumerate().filter(|(_, v)| v.scalar && v.stream.is_none() && v.faces_iso != s.iso).map(|(i, _)| i).collect();
        for i in stale {
            let (Some(src), Some(v)) = (scene.volumes.get(i), self.volumes.get_mut(i)) else { continue };
            let (faces, indirect, capacity) = face_buffers(gpu, src, s.iso)?;
            (v.faces, v.indirect, v.face_capacity, v.faces_iso) = (faces, indirect, capacity, s.iso);
            let push = v.build_push();
            self.pending_builds.retain(|(k, _)| *k != i);
            self.pending_builds.push((i, push));
        }
        Ok(())
    }

    /// Follows the transfer-function settings (tables rebuilt only on change).
    pub fn update_transfer(&mut self, gpu: &Gpu, s: &VoxelRenderSettings, file: Option<&TransferFunction>, generation: u64) -> GfxResult<()> {
        match self.tf.as_mut() {
            Some(tf) => tf.update(gpu, s, file, generation),
            None => Ok(()),
        }
    }

    /// Before recording frame slot `slot`: each bricked volume plans which bricks the camera at
    /// `eye` (world) needs under the transfer function and mode of `s`, and packs this frame's
    /// uploads into its staging buffer (see `volume_stream`).
    pub fn update_streams(&mut self, scene: &Scene, eye: DVec3, s: &VoxelRenderSettings, slot: usize) -> GfxResult<()> {
        let Some(tf) = self.tf.as_ref() else { return Ok(()) };
        let mode = if s.mode == crate::settings::VoxelRenderMode::RayMarch && s.scalar.is_projection() { s.scalar } else { ScalarMode::Iso };
        let vis = Visibility::new(mode, &tf.table, tf.window, s.iso, s.max_opacity);
        for (i, v) in self.volumes.iter_mut().enumerate() {
            let (Some(stream), Some(src)) = (v.stream.as_mut(), scene.volumes.get(i)) else { continue };
            let VolumeData::Scalar(data) = &src.data else { continue };
            let local = (v.rotation.transpose() * (eye - v.origin) / v.voxel_size).as_vec3();
            stream.update(&v.name, data, &vis, local, slot)?;
        }
        Ok(())
    }

    /// This frame's brick copies, per bricked volume (index, plan).
    pub fn take_stream_plans(&mut self) -> Vec<(usize, StreamPlan)> {
        self.volumes.iter_mut().enumerate().filter_map(|(i, v)| Some((i, v.stream.as_mut()?.take_plan()?))).collect()
    }

    /// (name, counters) of every bricked volume.
    pub fn brick_stats(&self) -> Vec<(String, BrickStats)> {
        self.volumes.iter().filter_map(|v| Some((v.name.clone(), v.stream.as_ref()?.stats.clone()))).collect()
    }

    /// This frame's transfer-function values for the push constants (defaults without volumes).
    pub fn tf_params(&self) -> TfParams {
        self.tf.as_ref().map(|t| t.params).unwrap_or(TfParams { window: (0.0, 1.0), empty_below: -1.0, iso_albedo: [1.0; 3] })
    }

    /// Records the GPU milliseconds of the builds in the last read-back frame (`build_ms`).
    pub fn note_build_times(&mut self, timings: &[(crate::graph::PassId, f64)]) {
        use crate::graph::PassId;
        for (k, v) in self.volumes.iter_mut().enumerate() {
            let k = k as u16;
            let t: Vec<(String, f64)> = timings
                .iter()
                .filter(|(p, _)| matches!(p, PassId::VolumeOccupancy(i) | PassId::VolumeOccupancyCoarse(i) | PassId::VoxelFacesReset(i) | PassId::VoxelFaces(i) if *i == k))
                .map(|(p, ms)| (p.to_string(), *ms))
                .collect();
            if !t.is_empty() {
                v.build_ms = t;
            }
        }
    }
}

/// The face list (sized from the CPU count of solid voxels at `iso`) and its indirect command.
fn face_buffers(gpu: &Gpu, v: &SceneVolume, iso: f32) -> GfxResult<(Buffer, Buffer, u32)> {
    // Exact on the CPU for the same quantised values; the margin covers rounding at the iso.
    let solid = v.occupied_count(iso);
    let capacity = (solid + solid / 100 + 64) as u32;
    let faces = Buffer::new(gpu, &format!("volume.{}.faces", v.name), capacity as u64 * 8, vk::BufferUsageFlags::STORAGE_BUFFER, MemoryLocation::GpuOnly)?;
    let indirect = Buffer::new(
        gpu,
        &format!("volume.{}.indirect", v.name),
        16,
        vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::INDIRECT_BUFFER | vk::BufferUsageFlags::TRANSFER_DST,
        MemoryLocation::GpuOnly,
    )?;
    Ok((faces, indirect, capacity))
}

fn upload(
    gpu: &Gpu,
    v: &SceneVolume,
    pool: &DescriptorPool,
    layouts: VolumeLayouts,
    samplers: (&Sampler, &Sampler),
    s: &VoxelRenderSettings,
    brick_options: &BrickOptions,
) -> GfxResult<VolumeGpu> {
    let bad = |why: String| GfxError::Invalid(format!("volume '{}': {why}", v.name));
    let n = v.dims.iter().map(|&d| d as usize).product::<usize>();
    let bricked = needs_bricks(gpu, v, brick_options);
    let max_side = if bricked { crate::scene::volume::MAX_SCALAR_SIDE } else { crate::scene::volume::MAX_VOLUME_SIDE };
    if v.dims.iter().any(|&d| d == 0 || d > max_side) {
        return Err(bad(format!("size {:?} outside 1..={max_side} per side", v.dims)));
    }
    if !(v.origin.is_finite() && v.voxel_size.is_finite() && v.voxel_size.min_element() > 0.0) {
        return Err(bad(format!("placement origin {} voxel size {} must be finite with a positive size", v.origin, v.voxel_size)));
    }
    let r = v.rotation;
    let orthonormal = (r.transpose() * r - glam::DMat3::IDENTITY).to_cols_array().iter().all(|e| e.abs() < 1e-4);
    if !orthonormal {
        return Err(bad(format!("rotation {r} must have orthonormal columns")));
    }
    let (lin, near) = samplers;
    let (image, bricks, coarse, stream) = match &v.data {
        VolumeData::Scalar(x) if x.len() == n && bricked => {
            // Occupancy from the CPU (the build passes would read a whole-volume image).
            let (g8, m8) = cell_maxima(v.dims, x, 8);
            let (g32, m32) = cell_maxima(v.dims, x, 32);
            let bricks = gpu.upload_image(&format!("volume.{}.bricks", v.name), ImageInfo::d3(OCCUPANCY_FORMAT, g8, vk::ImageUsageFlags::empty()), bytemuck::cast_slice(&m8))?;
            let coarse = gpu.upload_image(&format!("volume.{}.coarse", v.name), ImageInfo::d3(OCCUPANCY_FORMAT, g32, vk::ImageUsageFlags::empty()), bytemuck::cast_slice(&m32))?;
            let (mut stream, atlas) = BrickStream::new(gpu, v, x, brick_options)?;
            stream.note_gpu_bytes((m8.len() + m32.len()) as u64 * 4);
            (atlas, bricks, coarse, Some(stream))
        }
        data => {
            let (format, bytes): (vk::Format, &[u8]) = match data {
                VolumeData::Color(c) if c.len() == n => (COLOR_VOLUME_FORMAT, bytemuck::cast_slice(c)),
                VolumeData::Scalar(x) if x.len() == n => (SCALAR_VOLUME_FORMAT, bytemuck::cast_slice(x)),
                _ => return Err(bad(format!("data length does not match {:?}", v.dims))),
            };
            let image = gpu.upload_image(&format!("volume.{}", v.name), ImageInfo::d3(format, v.dims, vk::ImageUsageFlags::empty()), bytes)?;
            let occ_usage = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::SAMPLED;
            let bricks = Image::new(gpu, &format!("volume.{}.bricks", v.name), ImageInfo::d3(OCCUPANCY_FORMAT, side3(v.dims, 8), occ_usage))?;
            let coarse = Image::new(gpu, &format!("volume.{}.coarse", v.name), ImageInfo::d3(OCCUPANCY_FORMAT, side3(v.dims, 32), occ_usage))?;
            (image, bricks, coarse, None)
        }
    };
    // A bricked volume is never drawn from face lists: minimal ones, never built or drawn.
    let (faces, indirect, face_capacity) = if stream.is_some() { empty_face_buffers(gpu, &v.name)? } else { face_buffers(gpu, v, s.iso)? };
    let [march_set, accum_set, raster_set] = layouts.allocate(pool, &image, &bricks, &coarse, stream.as_ref().map(|st| &st.page), lin, near)?;
    Ok(VolumeGpu {
        name: v.name.clone(),
        dims: v.dims,
        origin: v.origin,
        voxel_size: v.voxel_size,
        rotation: v.rotation,
        scalar: v.is_scalar(),
        march_set,
        accum_set,
        raster_set,
        image,
        bricks,
        coarse,
        faces,
        indirect,
        draws: FaceDraws::ONE,
        face_capacity,
        faces_iso: s.iso,
        stream,
        build_ms: Vec::new(),
    })
}

/// Face buffers of a volume without face lists (bricked): one entry, never drawn.
fn empty_face_buffers(gpu: &Gpu, name: &str) -> GfxResult<(Buffer, Buffer, u32)> {
    let faces = Buffer::new(gpu, &format!("volume.{name}.faces"), 64, vk::BufferUsageFlags::STORAGE_BUFFER, MemoryLocation::GpuOnly)?;
    let usage = vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::INDIRECT_BUFFER | vk::BufferUsageFlags::TRANSFER_DST;
    let indirect = Buffer::new(gpu, &format!("volume.{name}.indirect"), 16, usage, MemoryLocation::GpuOnly)?;
    Ok((faces, indirect, 0))
}

impl VolumeGpu {
    /// Records the indirect draws of every face list (voxel raster, voxel shadows) from `args`,
    /// the graph's view of `indirect`.
    pub fn draw_faces(&self, rec: &crate::vk::Recorder, args: crate::vk::BufferRef) {
        for l in 0..self.draws.lists {
            rec.draw_indirect_multi(args, l as u64 * 16, self.draws.blocks, self.draws.stride);
        }
    }

    /// Records the indirect draws of the face lists of `blocks` only.
    pub fn draw_face_blocks(&self, rec: &crate::vk::Recorder, args: crate::vk::BufferRef, blocks: &[u32]) {
        for &b in blocks.iter().filter(|&&b| b < self.draws.blocks) {
            for l in 0..self.draws.lists {
                rec.draw_indirect_multi(args, b as u64 * self.draws.stride as u64 + l as u64 * 16, 1, self.draws.stride);
            }
        }
    }

    /// Push constants of the occupancy / face build (the face list's iso value and capacity).
    pub fn build_push(&self) -> VolumePush {
        let mut push = VolumePush { dims: [self.dims[0], self.dims[1], self.dims[2], if self.scalar { VOLUME_SCALAR } else { 0 }], ..Default::default() };
        push.params = [self.faces_iso, 0.0, self.face_capacity as f32, 0.0];
        push
    }

    /// Imports the volume's images (SHADER_READ_ONLY, read by anything before: a write waits
    /// for those readers) and buffers (states carried by the executor) into `g`.
    pub fn import(&self, g: &mut Graph<'_>) -> VolumeHandles {
        self.import_fresh(g, false)
    }

    /// `import`, with the voxel image entering UNDEFINED when `fresh` (a brick atlas before its
    /// first clear).
    pub fn import_fresh(&self, g: &mut Graph<'_>, fresh: bool) -> VolumeHandles {
        let read = |img: &Image| ImportedImage::owned(img, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL, vk::PipelineStageFlags2::ALL_COMMANDS, vk::AccessFlags2::NONE);
        let layout = if fresh { vk::ImageLayout::UNDEFINED } else { vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL };
        let n = &self.name;
        VolumeHandles {
            pages: self.stream.as_ref().map(|st| g.import(&format!("volume.{n}.pages"), read(&st.page))),
            image: g.import(&format!("volume.{n}"), ImportedImage::owned(&self.image, layout, vk::PipelineStageFlags2::ALL_COMMANDS, vk::AccessFlags2::NONE)),
            bricks: g.import(&format!("volume.{n}.bricks"), read(&self.bricks)),
            coarse: g.import(&format!("volume.{n}.coarse"), read(&self.coarse)),
            faces: g.import_buffer(&format!("volume.{n}.faces"), ImportedBuffer::owned(&self.faces)),
            indirect: g.import_buffer(&format!("volume.{n}.indirect"), ImportedBuffer::owned(&self.indirect)),
        }
    }

    /// This frame's push constants: the origin relative to the camera `eye` (subtracted in f64),
    /// the transfer function's values `tf` and the main directional light's index `light`.
    /// Clipping, shading and the scalar mode apply to scalar volumes only.
    pub fn push(&self, eye: DVec3, s: &VoxelRenderSettings, tf: &TfParams, light: Option<usize>) -> VolumePush {
        let o = (self.origin - eye).as_vec3();
        let vs = self.voxel_size.as_vec3();
        let mut flags = if self.scalar { VOLUME_SCALAR } else { 0 };
        if self.stream.is_some() {
            flags |= crate::gpu_types::VOLUME_BRICKED;
        }
        if s.show_normals {
            flags |= VOLUME_SHOW_NORMALS;
        }
        let (mut clip_lo, mut clip_hi, mut plane) = ([0.0; 3], [1.0; 3], [0.0, 0.0, 1.0, -1.0]);
        if self.scalar {
            let mode = match s.scalar {
                ScalarMode::Iso | ScalarMode::Accumulate => crate::gpu_types::VOLUME_MODE_COMPOSITE,
                ScalarMode::Mip => crate::gpu_types::VOLUME_MODE_MIP,
                ScalarMode::MinIp => crate::gpu_types::VOLUME_MODE_MINIP,
                ScalarMode::Average => crate::gpu_types::VOLUME_MODE_AVERAGE,
            };
            flags |= mode << VOLUME_MODE_SHIFT;
            if s.shading {
                flags |= VOLUME_SHADING;
            }
            if s.preintegrated && s.scalar == ScalarMode::Accumulate {
                flags |= VOLUME_PREINTEGRATED;
            }
            let c = &s.clip;
            (clip_lo, clip_hi) = c.box_bounds();
            if let Some(p) = c.plane.filter(|p| p.iter().all(|x| x.is_finite()) && p[..3].iter().any(|&x| x != 0.0)) {
                flags |= VOLUME_CLIP_PLANE;
                plane = p;
            }
        }
        let (w_lo, w_hi) = tf.window;
        let mut push = VolumePush {
            origin: [o.x, o.y, o.z, light.map(|l| l as f32).unwrap_or(-1.0)],
            voxel_size: [vs.x, vs.y, vs.z, s.cube_scale.clamp(0.01, 1.0)],
            dims: [self.dims[0], self.dims[1], self.dims[2], flags],
            params: [s.iso, s.step_size.clamp(1e-3, 64.0), s.max_steps.clamp(1, 1 << 16) as f32, s.max_opacity.clamp(0.0, 1.0)],
            iso_color: [tf.iso_albedo[0], tf.iso_albedo[1], tf.iso_albedo[2], tf.empty_below],
            window_axes: [w_lo, w_hi, 0.0, 0.0],
            clip_plane: plane,
            ..Default::default()
        };
        push.set_clip_box(clip_lo, clip_hi);
        push.set_axes(self.rotation.as_mat3());
        push
    }

    /// Push constants of the cube draw (the face list's capacity bounds the vertex shader's reads).
    pub fn raster_push(&self, eye: DVec3, s: &VoxelRenderSettings, tf: &TfParams) -> VolumePush {
        let mut p = self.push(eye, s, tf, None);
        p.params[2] = self.face_capacity as f32;
        p.params[0] = self.faces_iso;
        p
    }
}

//! A persistent GPU voxel volume (R32_UINT 3D storage images written by the GPU voxelizer), its
//! readback, and the voxelizer's input geometry (the CPU voxelizer's `VoxelizeInput`s uploaded
//! once: one vertex and index buffer, one base-colour texture set per mesh).
#![deny(unsafe_code)]
use crate::gpu_types::VoxelizeVertex;
use crate::graph::{Graph, Handle, Image as GraphImage, ImportedImage};
use crate::voxel::bricks::BrickMap;
use crate::voxel::input::VoxelizeInput;
use crate::voxel::storage::{pack_normal, Voxel, VoxelWrite};
use crate::voxel::voxelize::GridMapping;
use crate::vk::{raw as vk, Buffer, DescriptorPool, GfxError, GfxResult, Gpu, Image, ImageInfo, MemoryLocation, Sampler, SamplerInfo};

pub const VOLUME_FORMAT: vk::Format = vk::Format::R32_UINT;
/// Usage of both volume images.
const VOLUME_USAGE: vk::ImageUsageFlags = vk::ImageUsageFlags::from_raw(
    vk::ImageUsageFlags::STORAGE.as_raw() | vk::ImageUsageFlags::TRANSFER_DST.as_raw() | vk::ImageUsageFlags::TRANSFER_SRC.as_raw(),
);

/// The GPU volume. Each texel of `color` / `normal` is a packed running average: rgb (or the
/// normal mapped to 0..1) in bits 0..23, the number of triangles averaged (saturating at 255) in
/// bits 24..31; 0 means empty, so `color != 0` is occupancy.
pub struct VoxelVolume {
    pub dims: [u32; 3],
    pub color: Image,
    pub normal: Image,
}

impl VoxelVolume {
    /// Checks `dims` against the device's `maxImageDimension3D` (clear error naming both).
    pub fn check_dims(gpu: &Gpu, dims: [u32; 3]) -> GfxResult<()> {
        let max = gpu.limits().max_image_dimension3_d;
        if let Some(&d) = dims.iter().find(|&&d| d == 0 || d > max) {
            return Err(GfxError::Invalid(format!(
                "voxel resolution {}x{}x{} is not supported: side {d} is outside 1..={max} (the device's maxImageDimension3D)",
                dims[0], dims[1], dims[2]
            )));
        }
        // The per-image byte limit (lavapipe: 4 GiB - 1, so a 1024³ R32 volume, exactly 4 GiB,
        // does not fit although each side does).
        let bytes = dims.iter().map(|&d| d as u64).product::<u64>() * 4;
        if let Some(limit) = gpu.max_image_resource_size(VOLUME_FORMAT, vk::ImageType::TYPE_3D, VOLUME_USAGE) {
            if bytes > limit {
                return Err(GfxError::Invalid(format!(
                    "voxel resolution {}x{}x{} is not supported: its {bytes}-byte volume image exceeds the device's maxResourceSize of {limit} bytes for {VOLUME_FORMAT:?} 3D images",
                    dims[0], dims[1], dims[2]
                )));
            }
        }
        Ok(())
    }

    pub fn new(gpu: &Gpu, name: &str, dims: [u32; 3]) -> GfxResult<Self> {
        Self::check_dims(gpu, dims)?;
        let color = Image::new(gpu, &format!("{name}.color"), ImageInfo::d3(VOLUME_FORMAT, dims, VOLUME_USAGE))?;
        let normal = Image::new(gpu, &format!("{name}.normal"), ImageInfo::d3(VOLUME_FORMAT, dims, VOLUME_USAGE))?;
        Ok(Self { dims, color, normal })
    }

    pub fn voxel_count(&self) -> u64 {
        self.dims.iter().map(|&d| d as u64).product()
    }

    fn imported(&self, img: &Image, initial: (vk::ImageLayout, vk::PipelineStageFlags2, vk::AccessFlags2)) -> crate::graph::ImageImport {
        ImportedImage::owned(img, initial.0, initial.1, initial.2)
    }

    /// Imports both images into `g` with their contents discarded (a voxelization clears them
    /// first; the barrier from ALL_COMMANDS orders after every earlier use on the queue).
    pub fn import_discard(&self, g: &mut Graph<'_>, name: &str) -> (Handle<GraphImage>, Handle<GraphImage>) {
        let s = (vk::ImageLayout::UNDEFINED, vk::PipelineStageFlags2::ALL_COMMANDS, vk::AccessFlags2::empty());
        (g.import(&format!("{name}.color"), self.imported(&self.color, s)), g.import(&format!("{name}.normal"), self.imported(&self.normal, s)))
    }

    /// Imports both images keeping their contents, as left by a graph that exported them with
    /// `Access::StorageRead` (GENERAL layout).
    pub fn import_written(&self, g: &mut Graph<'_>, name: &str) -> (Handle<GraphImage>, Handle<GraphImage>) {
        let s = (vk::ImageLayout::GENERAL, vk::PipelineStageFlags2::ALL_COMMANDS, vk::AccessFlags2::MEMORY_WRITE);
        (g.import(&format!("{name}.color"), self.imported(&self.color, s)), g.import(&format!("{name}.normal"), self.imported(&self.normal, s)))
    }

    /// A host-visible buffer large enough for one image of this volume.
    pub fn readback_buffer(&self, gpu: &Gpu, name: &str) -> GfxResult<Buffer> {
        Buffer::new(gpu, name, self.voxel_count() * 4, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu)
    }
}

/// A volume read back to the host: one packed u32 per voxel, x fastest.
#[derive(Clone, Debug)]
pub struct VolumeReadback {
    pub dims: [u32; 3],
    pub color: Vec<u32>,
    pub normal: Vec<u32>,
}

fn unpack_avg(p: u32) -> [f32; 3] {
    [p & 255, (p >> 8) & 255, (p >> 16) & 255].map(|c| c as f32 / 255.0)
}

impl VolumeReadback {
    pub fn index(&self, p: [u32; 3]) -> usize {
        (p[0] + self.dims[0] * (p[1] + self.dims[1] * p[2])) as usize
    }
    pub fn occupied(&self, p: [u32; 3]) -> bool {
        self.color.get(self.index(p)).is_some_and(|&c| c != 0)
    }
    pub fn count(&self) -> usize {
        self.color.iter().filter(|&&c| c != 0).count()
    }
    /// Number of triangles that hit voxel `p` (saturating at 255).
    pub fn hits(&self, p: [u32; 3]) -> u32 {
        self.color.get(self.index(p)).map(|c| c >> 24).unwrap_or(0)
    }
    /// Average colour (rgb, alpha 255) and unit normal of voxel `p`, if occupied.
    pub fn voxel(&self, p: [u32; 3]) -> Option<Voxel> {
        let i = self.index(p);
        let c = *self.color.get(i)?;
        if c == 0 {
            return None;
        }
        let rgb = unpack_avg(c).map(|v| (v * 255.0).round() as u8);
        let n = unpack_avg(self.normal.get(i).copied().unwrap_or(0)).map(|v| v * 2.0 - 1.0);
        Some(Voxel { rgba: [rgb[0], rgb[1], rgb[2], 255], normal: pack_normal(n) })
    }
    /// The occupied voxels as a scene volume placed by `mapping` (what the GPU voxelizer wrote,
    /// read back: the renderer then uploads it like any colour volume).
    pub fn to_scene_volume(&self, name: &str, mapping: &GridMapping) -> Result<crate::scene::SceneVolume, String> {
        let f = |v: [f32; 3]| glam::DVec3::from(v.map(f64::from));
        crate::scene::SceneVolume::from_voxels(name, &self.to_brickmap(), f(mapping.origin), f(mapping.voxel_size))
    }

    /// The occupied voxels as a sparse brick map (same layout as the CPU voxelizer's output).
    pub fn to_brickmap(&self) -> BrickMap {
        let mut m = BrickMap::new(self.dims);
        for z in 0..self.dims[2] {
            for y in 0..self.dims[1] {
                for x in 0..self.dims[0] {
                    if let Some(v) = self.voxel([x, y, z]) {
                        m.set([x, y, z], v);
                    }
                }
            }
        }
        m
    }
}

/// One mesh of the uploaded geometry.
#[derive(Clone, Copy, Debug)]
pub struct GeometryMesh {
    pub first_index: u32,
    pub index_count: u32,
    pub base_color: [f32; 4],
    pub textured: bool,
    /// Linear emitted radiance (zero: none).
    pub emissive: [f32; 3],
    /// Descriptor set 1 (base-colour texture) of the voxelize pipeline.
    pub set: vk::DescriptorSet,
}

/// The voxelizer's input on the GPU: world-space positions and uvs, exactly the f32 values the
/// CPU voxelizer reads, so both map the same triangles through the same `GridMapping`.
pub struct VoxelizeGeometry {
    pub vertices: Buffer,
    pub indices: Buffer,
    pub meshes: Vec<GeometryMesh>,
    pub triangles: usize,
    /// The largest emitted radiance component of any mesh (0: nothing emits).
    pub emissive_max: f32,
    pub bounds: Option<([f32; 3], [f32; 3])>,
    _textures: Vec<Image>,
    _sampler: Sampler,
    _pool: DescriptorPool,
}

impl VoxelizeGeometry {
    /// Uploads `inputs`; `layout` is set 1 of the voxelize pipeline, `binding` its texture binding.
    pub fn new(gpu: &Gpu, inputs: &[VoxelizeInput], layout: vk::DescriptorSetLayout, binding: u32) -> GfxResult<Self> {
        let mut vertices = Vec::new();
        let mut indices = Vec::new();
        let sampler = Sampler::new(
            gpu,
            "voxelize.sampler",
            SamplerInfo { wrap_u: vk::SamplerAddressMode::REPEAT, wrap_v: vk::SamplerAddressMode::REPEAT, ..SamplerInfo::NEAREST_CLAMP },
        )?;
        let pool = DescriptorPool::new(gpu, "voxelize.textures.pool", inputs.len().max(1) as u32, 1)?;
        let white = gpu.upload_texture("voxelize.white", 1, 1, &[255; 4], false, false)?;
        let mut textures = Vec::new();
        let mut meshes = Vec::new();
        for (i, m) in inputs.iter().enumerate() {
            m.validate(i).map_err(|e| GfxError::Invalid(format!("voxelize input: {e}")))?;
            let base = vertices.len() as u32;
            for (k, p) in m.positions.iter().enumerate() {
                let uv = m.uvs.as_ref().and_then(|u| u.get(k)).copied().unwrap_or([0.0; 2]);
                vertices.push(VoxelizeVertex { position: *p, uv });
            }
            let first_index = indices.len() as u32;
            indices.extend(m.indices.iter().map(|&i| i + base));
            let tex = match (&m.texture, &m.uvs) {
                (Some(t), Some(_)) if t.width > 0 && t.height > 0 && t.pixels.len() >= (t.width * t.height * 4) as usize => {
                    Some(gpu.upload_texture(&format!("voxelize.texture{i}"), t.width, t.height, &t.pixels, false, false)?)
                }
                _ => None,
            };
            let view = tex.as_ref().map(|t| t.view).unwrap_or(white.view);
            let set = pool.allocate_images(layout, &[(binding, view, sampler.raw)])?;
            meshes.push(GeometryMesh { first_index, index_count: m.indices.len() as u32, base_color: m.base_color, textured: tex.is_some(), emissive: m.emissive, set });
            textures.extend(tex);
        }
        textures.push(white);
        if indices.is_empty() {
            return Err(GfxError::Invalid("voxelize input has no triangles".into()));
        }
        let vb = gpu.upload_buffer("voxelize.vertices", bytemuck::cast_slice(&vertices), vk::BufferUsageFlags::VERTEX_BUFFER)?;
        let ib = gpu.upload_buffer("voxelize.indices", bytemuck::cast_slice(&indices), vk::BufferUsageFlags::INDEX_BUFFER)?;
        Ok(Self {
            vertices: vb,
            indices: ib,
            emissive_max: meshes.iter().flat_map(|m| m.emissive).fold(0.0, f32::max),
            meshes,
            triangles: indices.len() / 3,
            bounds: VoxelizeInput::bounds(inputs),
            _textures: textures,
            _sampler: sampler,
            _pool: pool,
        })
    }

    /// Replaces the vertices with those of `inputs` (the same meshes moved: equal vertex and
    /// index counts) in a new host-written buffer, with no submit; the old buffer goes to the
    /// deletion queue (frames in flight keep reading it). Returns false when the meshes differ
    /// (the caller uploads a new geometry).
    pub fn update_vertices(&mut self, gpu: &Gpu, inputs: &[VoxelizeInput]) -> GfxResult<bool> {
        let same = inputs.len() == self.meshes.len() && inputs.iter().zip(&self.meshes).all(|(m, g)| m.indices.len() as u32 == g.index_count);
        let mut vertices = Vec::new();
        for m in inputs {
            for (k, p) in m.positions.iter().enumerate() {
                let uv = m.uvs.as_ref().and_then(|u| u.get(k)).copied().unwrap_or([0.0; 2]);
                vertices.push(VoxelizeVertex { position: *p, uv });
            }
        }
        if !same || vertices.len() as u64 * std::mem::size_of::<VoxelizeVertex>() as u64 != self.vertices.size {
            return Ok(false);
        }
        self.vertices = Buffer::with_data(gpu, "voxelize.vertices", bytemuck::cast_slice(&vertices), vk::BufferUsageFlags::VERTEX_BUFFER)?;
        self.bounds = VoxelizeInput::bounds(inputs);
        Ok(true)
    }

    /// The grid mapping the CPU voxelizer would fit to these bounds at `resolution`³.
    pub fn mapping(&self, resolution: u32) -> GfxResult<GridMapping> {
        let b = self.bounds.ok_or_else(|| GfxError::Invalid("voxelize input has no finite positions".into()))?;
        GridMapping::fit(b, crate::voxel::voxelize::Resolution::Cube(resolution)).map_err(|e| GfxError::Invalid(format!("grid mapping: {e}")))
    }
}

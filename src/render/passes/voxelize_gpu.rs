//! GPU voxelizer (the original engine's geometry-shader method, on Vulkan): a transfer pass
//! clears the volume, then one graphics pass with no attachments (render area = the voxel
//! resolution) draws every mesh. `voxelize.vert` maps world to grid space with the CPU
//! voxelizer's `GridMapping`; `voxelize.geom` picks each triangle's dominant axis and enlarges it
//! for conservative coverage (Hasselgren, Akenine-Moeller and Ohlsson, "Conservative
//! Rasterization", GPU Gems 2, 2005); `voxelize.frag` tests every voxel of the pixel's depth
//! range against the triangle with the SAT test of Akenine-Moeller (2001) on closed boxes and
//! averages colour and normal into R32_UINT 3D images with compare-and-swap. The set written is
//! therefore a superset of the CPU exact set (same grid, same closed-box rule).
#![deny(unsafe_code)]
use crate::gpu_types::{VoxelizePush, VoxelizeVertex};
use crate::graph::{Executor, Graph, Handle, Image, PassId};
use crate::render::voxel_volume::{VolumeReadback, VoxelVolume, VoxelizeGeometry};
use crate::shaders::gen::{voxelize_frag, voxelize_geom, voxelize_hw_geom, voxelize_vert};
use crate::shaders::ShaderLibrary;
use crate::voxel::voxelize::GridMapping;
use crate::vk::{raw as vk, Buffer, GfxError, GfxResult, Gpu, GraphicsDesc, PassKind, Pipeline};

/// Settings of the GPU voxelizer.
#[derive(Clone, Debug, PartialEq)]
pub struct VoxelizeGpuSettings {
    pub enabled: bool,
    /// Voxels along the longest side of the model bounds (cubic voxels, as `Resolution::Cube`).
    pub resolution: u32,
    /// Re-voxelize every frame (the original engine's real-time mode); otherwise only on demand.
    pub auto_refresh: bool,
    /// Boxes (and the rasterized footprint) are inflated by this many voxels so float rounding
    /// and rasterization tie rules never drop a touching voxel. 1e-3 exceeds the f32 spacing of
    /// grid coordinates up to 4096 (4.9e-4); with 0, triangles lying exactly on grid planes
    /// (SimpleMeshes) lose about 5% of their voxels.
    pub epsilon: f32,
}

impl Default for VoxelizeGpuSettings {
    fn default() -> Self {
        Self { enabled: true, resolution: 128, auto_refresh: false, epsilon: 1e-3 }
    }
}

impl VoxelizeGpuSettings {
    /// Whether a frame should voxelize: every frame in real-time mode, else when requested.
    pub fn should_run(&self, requested: bool) -> bool {
        self.enabled && (self.auto_refresh || requested)
    }
}

pub struct VoxelizeGpuPass {
    pipeline: Pipeline,
    /// Coverage from VK_EXT_conservative_rasterization instead of the geometry-shader enlargement.
    pub hardware_conservative: bool,
}

/// What the voxelizer averages into the colour volume.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VoxelizeContent {
    /// Every mesh's base colour (x texture).
    Albedo,
    /// Only the emissive meshes, their emitted radiance over `VoxelizeGeometry::emissive_max`
    /// (GI's emission volume; the normals are written too, but not read).
    Emission,
}

/// Which of the geometry's meshes a voxelization draws.
#[derive(Clone, Copy, Debug)]
pub enum MeshSelection<'a> {
    All,
    /// Mesh `i` when `mask[i] == want` (GI's static and dynamic instances).
    Where(&'a [bool], bool),
}

impl MeshSelection<'_> {
    pub fn draws(&self, i: usize) -> bool {
        match *self {
            MeshSelection::All => true,
            MeshSelection::Where(mask, want) => mask.get(i).copied().unwrap_or(false) == want,
        }
    }
}

pub struct VoxelizeGpuInputs<'a> {
    pub geometry: &'a VoxelizeGeometry,
    pub content: VoxelizeContent,
    /// Must be the mapping the volume was sized for (`mapping.dims == volume dims`).
    pub mapping: GridMapping,
    /// The volume's images (imported): cleared and overwritten by this pass, or with `clear`
    /// false added to (what they hold must be written before, e.g. by `add_copy`).
    pub color: Handle<Image>,
    pub normal: Handle<Image>,
    pub clear: bool,
    pub meshes: MeshSelection<'a>,
}

pub struct VoxelizeGpuOutputs {
    pub color: Handle<Image>,
    pub normal: Handle<Image>,
}

/// What one blocking voxelization measured and read back.
#[derive(Clone, Debug)]
pub struct VoxelizeGpuRun {
    /// GPU milliseconds of the clear and voxelize passes (timestamps).
    pub clear_ms: f64,
    pub voxelize_ms: f64,
    pub readback: Option<VolumeReadback>,
}

impl VoxelizeGpuPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        let stride = std::mem::size_of::<VoxelizeVertex>() as u32;
        let attr = |location, format, offset| vk::VertexInputAttributeDescription { location, binding: 0, format, offset };
        // Hardware conservative rasterization where the device has it (the shader then emits
        // the projected triangle unchanged); the geometry-shader enlargement otherwise.
        let hardware_conservative = gpu.device().features.conservative_rasterization;
        let geometry = if hardware_conservative { shaders.get(voxelize_hw_geom::FILE)? } else { shaders.get(voxelize_geom::FILE)? };
        let pipeline = Pipeline::graphics(
            gpu,
            &GraphicsDesc {
                geometry: Some(geometry),
                fragment: Some(shaders.get(voxelize_frag::FILE)?),
                vertex_bindings: vec![vk::VertexInputBindingDescription { binding: 0, stride, input_rate: vk::VertexInputRate::VERTEX }],
                vertex_attributes: vec![
                    attr(0, vk::Format::R32G32B32_SFLOAT, std::mem::offset_of!(VoxelizeVertex, position) as u32),
                    attr(1, vk::Format::R32G32_SFLOAT, std::mem::offset_of!(VoxelizeVertex, uv) as u32),
                ],
                conservative: hardware_conservative,
                ..GraphicsDesc::new("voxelize_gpu", shaders.get(voxelize_vert::FILE)?)
            },
        )?;
        Ok(Self { pipeline, hardware_conservative })
    }

    /// Uploads voxelizer input for this pass (textures bound in set 1 of its pipeline).
    pub fn upload(&self, gpu: &Gpu, inputs: &[crate::voxel::input::VoxelizeInput]) -> GfxResult<VoxelizeGeometry> {
        let b = voxelize_frag::BASE_COLOR_MAP;
        let layout = self.pipeline.set_layout(b.set).ok_or_else(|| GfxError::Invalid("voxelize_gpu: no texture set layout".into()))?;
        VoxelizeGeometry::new(gpu, inputs, layout, b.binding)
    }

    /// Clears a volume's colour and normal images (empty voxels).
    pub fn add_clear<'a>(&'a self, g: &mut Graph<'a>, color: &mut Handle<Image>, normal: &mut Handle<Image>) {
        let (hc, hn) = (color.clone(), normal.clone());
        g.pass(PassId::VoxelizeClear, PassKind::Transfer).transfer_dst(color).transfer_dst(normal).record(move |ctx| {
            for h in [&hc, &hn] {
                ctx.rec.clear_color_image_u32(ctx.image(h)?.image, vk::ImageLayout::TRANSFER_DST_OPTIMAL, 0);
            }
            Ok(())
        });
    }

    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: VoxelizeGpuInputs<'a>, s: &VoxelizeGpuSettings) -> VoxelizeGpuOutputs {
        let (mut color, mut normal) = (i.color, i.normal);
        if i.clear {
            self.add_clear(g, &mut color, &mut normal);
        }
        let m = i.mapping;
        let side = m.dims.iter().copied().max().unwrap_or(1);
        let mut push = VoxelizePush {
            origin: [m.origin[0], m.origin[1], m.origin[2], s.epsilon],
            voxel_size: [m.voxel_size[0], m.voxel_size[1], m.voxel_size[2], 0.0],
            dims: [m.dims[0], m.dims[1], m.dims[2], side],
            ..Default::default()
        };
        let (geo, content, selection) = (i.geometry, i.content, i.meshes);
        let p = &self.pipeline;
        g.pass(PassId::Voxelize, PassKind::Graphics)
            .storage_rw(voxelize_frag::COLOR_VOLUME, &mut color)
            .storage_rw(voxelize_frag::NORMAL_VOLUME, &mut normal)
            .render_area(vk::Extent2D { width: side, height: side })
            .record(move |ctx| {
                ctx.bind(p)?;
                ctx.rec.bind_vertex_buffer(&geo.vertices);
                ctx.rec.bind_index_buffer(&geo.indices);
                let emits = |m: &&crate::render::voxel_volume::GeometryMesh| content == VoxelizeContent::Albedo || m.emissive.iter().any(|&c| c > 0.0);
                let selected = geo.meshes.iter().enumerate().filter(|(k, _)| selection.draws(*k)).map(|(_, m)| m);
                for mesh in selected.filter(|m| m.index_count > 0).filter(emits) {
                    ctx.rec.bind_set(p, voxelize_frag::BASE_COLOR_MAP.set, mesh.set);
                    (push.base_color, push.flags) = match content {
                        VoxelizeContent::Albedo => (mesh.base_color, [mesh.textured as u32, 0, 0, 0]),
                        VoxelizeContent::Emission => {
                            let e = mesh.emissive.map(|c| c / geo.emissive_max.max(1e-12));
                            ([e[0], e[1], e[2], 1.0], [0; 4])
                        }
                    };
                    ctx.rec.push_constants(p, bytemuck::bytes_of(&push))?;
                    ctx.rec.draw_indexed(mesh.index_count, mesh.first_index, 0);
                }
                Ok(())
            });
        VoxelizeGpuOutputs { color, normal }
    }

    /// Copies boxes of a voxelization (`src`'s colour and normal images) into `dst`'s, each
    /// region `(src offset, dst offset, extent)`: GI's static voxels under the dynamic instances
    /// voxelized next (`clear: false`), a clipmap level's kept voxels and new slabs.
    pub fn add_copy<'a>(&'a self, g: &mut Graph<'a>, src: (&Handle<Image>, &Handle<Image>), dst: (Handle<Image>, Handle<Image>), regions: Vec<([i32; 3], [i32; 3], [u32; 3])>) -> VoxelizeGpuOutputs {
        let (mut color, mut normal) = dst;
        let pairs = [(src.0.clone(), color.clone()), (src.1.clone(), normal.clone())];
        g.pass(PassId::VoxelizeCopy, PassKind::Transfer)
            .transfer_src(src.0)
            .transfer_src(src.1)
            // The texels the regions do not cover keep what they hold (a clipmap scroll copies
            // the kept voxels, then each slab).
            .transfer_dst_keep(&mut color)
            .transfer_dst_keep(&mut normal)
            .record(move |ctx| {
                for (s, d) in &pairs {
                    let (s, d) = (ctx.image(s)?.image, ctx.image(d)?.image);
                    ctx.rec.copy_image_regions(s, vk::ImageLayout::TRANSFER_SRC_OPTIMAL, d, vk::ImageLayout::TRANSFER_DST_OPTIMAL, &regions);
                }
                Ok(())
            });
        VoxelizeGpuOutputs { color, normal }
    }

    /// Voxelizes `geometry` into `volume` in one blocking submit (graph: clear, voxelize and,
    /// when `readback`, a copy to the host), returning the GPU pass times.
    pub fn run_blocking(
        &self,
        gpu: &Gpu,
        executor: &mut Executor,
        geometry: &VoxelizeGeometry,
        volume: &VoxelVolume,
        mapping: GridMapping,
        s: &VoxelizeGpuSettings,
        readback: bool,
    ) -> GfxResult<VoxelizeGpuRun> {
        if mapping.dims != volume.dims {
            return Err(GfxError::Invalid(format!("voxelize_gpu: mapping dims {:?} differ from the volume's {:?}", mapping.dims, volume.dims)));
        }
        VoxelVolume::check_dims(gpu, mapping.dims)?;
        let buffers = if readback {
            Some((volume.readback_buffer(gpu, "voxelize.readback.color")?, volume.readback_buffer(gpu, "voxelize.readback.normal")?))
        } else {
            None
        };
        let side = mapping.dims.iter().copied().max().unwrap_or(1);
        let mut g = Graph::new(vk::Extent2D { width: side, height: side });
        let (color, normal) = volume.import_discard(&mut g, "voxelize");
        let out = self.add(&mut g, VoxelizeGpuInputs { geometry, content: VoxelizeContent::Albedo, mapping, color, normal, clear: true, meshes: MeshSelection::All }, s);
        match &buffers {
            Some((bc, bn)) => add_readback(&mut g, &out, volume.dims, bc, bn),
            None => {
                g.export(&out.color, crate::vk::Access::StorageRead);
                g.export(&out.normal, crate::vk::Access::StorageRead);
            }
        }
        gpu.one_shot(|rec| executor.execute(g, rec, 0).map(|_| ()))?;
        executor.frame_finished(0, gpu.shared.current_frame());
        let ms = |p: PassId| executor.timing(p).unwrap_or(f64::NAN);
        let readback = match &buffers {
            Some((bc, bn)) => Some(VolumeReadback {
                dims: volume.dims,
                color: bytemuck::pod_collect_to_vec(bc.read()?),
                normal: bytemuck::pod_collect_to_vec(bn.read()?),
            }),
            None => None,
        };
        Ok(VoxelizeGpuRun { clear_ms: ms(PassId::VoxelizeClear), voxelize_ms: ms(PassId::Voxelize), readback })
    }
}

/// Copies both volume images into host-visible buffers (a side-effect pass).
fn add_readback<'a>(g: &mut Graph<'a>, out: &VoxelizeGpuOutputs, dims: [u32; 3], color: &'a Buffer, normal: &'a Buffer) {
    let (hc, hn) = (out.color.clone(), out.normal.clone());
    let extent = vk::Extent3D { width: dims[0], height: dims[1], depth: dims[2] };
    // Graph buffers: the exports publish the copies to the host.
    let mut bc = g.import_buffer("voxelize.readback.color", crate::graph::ImportedBuffer::owned(color));
    let mut bn = g.import_buffer("voxelize.readback.normal", crate::graph::ImportedBuffer::owned(normal));
    let (rc, rn) = (bc.clone(), bn.clone());
    g.pass(PassId::VoxelizeReadback, PassKind::Transfer)
        .transfer_src(&out.color)
        .transfer_src(&out.normal)
        .transfer_dst(&mut bc)
        .transfer_dst(&mut bn)
        .side_effect()
        .record(move |ctx| {
            ctx.rec.copy_image3d_to_buffer(ctx.image(&hc)?.image, vk::ImageLayout::TRANSFER_SRC_OPTIMAL, extent, ctx.buffer(&rc)?);
            ctx.rec.copy_image3d_to_buffer(ctx.image(&hn)?.image, vk::ImageLayout::TRANSFER_SRC_OPTIMAL, extent, ctx.buffer(&rn)?);
            Ok(())
        });
    g.export(&bc, crate::vk::Access::HostRead);
    g.export(&bn, crate::vk::Access::HostRead);
}

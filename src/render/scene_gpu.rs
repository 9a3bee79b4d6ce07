//! The GPU copy of a scene: one vertex and one index buffer for every mesh, textures (default
//! ones until the real ones stream in), samplers, the material table, and one point buffer per
//! point cloud.
#![deny(unsafe_code)]
use crate::gpu_types::*;
use crate::scene::{AlphaMode, Filter, Material, SamplerDesc, Scene, TextureRef, Vertex, Wrap};
use crate::vk::{raw as vk, Buffer, DescriptorPool, GfxResult, Gpu, Image, Sampler, SamplerInfo};
use std::collections::HashMap;

#[derive(Clone, Copy, Debug)]
pub struct MeshRange {
    pub first_index: u32,
    pub index_count: u32,
    pub vertex_offset: i32,
}

/// The image and sampler bound for each material map slot (set 1 of the G-buffer pass), in
/// binding order: base colour, normal, metallic-roughness, specular, emissive, occlusion, height.
pub type MaterialTextures = [(vk::ImageView, vk::Sampler); 7];

/// Binding numbers of set 1, in `MaterialTextures` order (from shader reflection).
pub fn material_bindings() -> [u32; 7] {
    use crate::shaders::gen::gbuffer_frag as f;
    [f::BASE_COLOR_MAP, f::NORMAL_MAP, f::METALLIC_ROUGHNESS_MAP, f::SPECULAR_MAP, f::EMISSIVE_MAP, f::OCCLUSION_MAP, f::HEIGHT_MAP].map(|b| b.binding)
}

/// One point cloud on the GPU: its points (`GpuPoint`, a storage buffer) and placement.
pub struct PointCloudGpu {
    pub points: Buffer,
    pub count: u32,
    /// World position the points are relative to.
    pub origin: glam::DVec3,
    pub size: crate::scene::PointSize,
    /// World diameter of the discs the cloud casts into the shadow map (the splat size, or for
    /// screen-size points the size their spacing gives).
    pub shadow_size: f32,
    pub casts_shadow: bool,
}

impl PointCloudGpu {
    pub fn new(gpu: &Gpu, c: &crate::scene::ScenePointCloud) -> GfxResult<Self> {
        let points: Vec<GpuPoint> = (0..c.len())
            .map(|i| {
                let n = c.normals.as_ref().map(|n| n[i]).filter(|n| *n != glam::Vec3::ZERO).map(|n| [n.x, n.y, n.z, 1.0]).unwrap_or([0.0; 4]);
                GpuPoint { position: c.positions[i].to_array(), color: u32::from_le_bytes(c.colors[i]), normal: n }
            })
            .collect();
        let points = gpu.upload_buffer(&format!("points.{}", c.name), bytemuck::cast_slice(&points), vk::BufferUsageFlags::STORAGE_BUFFER)?;
        let shadow_size = match c.size {
            crate::scene::PointSize::World(w) => w,
            crate::scene::PointSize::Screen(_) => crate::scene::point_cloud::auto_splat_size(&c.bounds(), c.len()),
        };
        Ok(Self { points, count: c.len() as u32, origin: c.origin, size: c.size, shadow_size, casts_shadow: c.casts_shadow })
    }
}

pub struct SceneGpu {
    /// One per `Scene::point_clouds` entry (non-empty clouds only).
    pub point_clouds: Vec<PointCloudGpu>,
    pub vertices: Option<Buffer>,
    pub indices: Option<Buffer>,
    pub meshes: Vec<MeshRange>,
    pub materials: Buffer,
    pub material_data: Vec<GpuMaterial>,
    pub material_textures: Vec<MaterialTextures>,
    /// One descriptor set per material (set 1 of the G-buffer pipelines).
    pub material_sets: Vec<vk::DescriptorSet>,
    pool: Option<DescriptorPool>,
    /// Uploaded textures per (scene texture index, sRGB).
    textures: HashMap<(usize, bool), Image>,
    samplers: HashMap<SamplerDesc, Sampler>,
    defaults: Defaults,
    /// Bytes uploaded for geometry and textures.
    pub bytes: u64,
}

struct Defaults {
    white: Image,
    flat_normal: Image,
    black: Image,
    sampler: Sampler,
}

fn sampler_info(d: &SamplerDesc) -> SamplerInfo {
    let f = |f: Filter| match f {
        Filter::Nearest => vk::Filter::NEAREST,
        Filter::Linear => vk::Filter::LINEAR,
    };
    let w = |w: Wrap| match w {
        Wrap::Repeat => vk::SamplerAddressMode::REPEAT,
        Wrap::ClampToEdge => vk::SamplerAddressMode::CLAMP_TO_EDGE,
        Wrap::MirroredRepeat => vk::SamplerAddressMode::MIRRORED_REPEAT,
    };
    SamplerInfo {
        mag: f(d.mag),
        min: f(d.min),
        mip: if d.mip == Filter::Nearest { vk::SamplerMipmapMode::NEAREST } else { vk::SamplerMipmapMode::LINEAR },
        wrap_u: w(d.wrap_u),
        wrap_v: w(d.wrap_v),
        anisotropy: d.mipmaps,
    }
}

pub fn gpu_material(m: &Material, use_maps: bool) -> GpuMaterial {
    let mut maps = 0;
    if use_maps {
        let mm = &m.maps;
        for (present, bit) in [
            (mm.base_color.is_some(), MAP_BASE_COLOR),
            (mm.normal.is_some(), MAP_NORMAL),
            (mm.metallic_roughness.is_some(), MAP_METALLIC_ROUGHNESS),
            (mm.specular.is_some(), MAP_SPECULAR),
            (mm.emissive.is_some(), MAP_EMISSIVE),
            (mm.occlusion.is_some(), MAP_OCCLUSION),
            (mm.height.is_some(), MAP_HEIGHT),
        ] {
            if present {
                maps |= bit;
            }
        }
    }
    let (alpha, cutoff) = match m.alpha_mode {
        AlphaMode::Opaque => (ALPHA_OPAQUE, 0.0),
        AlphaMode::Mask { cutoff } => (ALPHA_MASK, cutoff),
        AlphaMode::Blend => (ALPHA_BLEND, 0.0),
    };
    let e = m.emissive_strength;
    GpuMaterial {
        base_color: m.base_color,
        emissive: [m.emissive[0] * e, m.emissive[1] * e, m.emissive[2] * e, 0.0],
        ambient: [m.ambient[0], m.ambient[1], m.ambient[2], 0.0],
        diffuse: [m.diffuse[0], m.diffuse[1], m.diffuse[2], 0.0],
        specular: [m.specular[0], m.specular[1], m.specular[2], m.shininess],
        pbr: [m.metallic, m.roughness, m.normal_scale, m.occlusion_strength],
        extra: [cutoff, m.height_scale, 0.0, 0.0],
        flags: [maps, alpha, m.double_sided as u32, 0],
    }
}

impl SceneGpu {
    pub fn new(gpu: &Gpu, scene: &Scene, use_maps: bool, layout: vk::DescriptorSetLayout) -> GfxResult<Self> {
        let mut vertices: Vec<Vertex> = Vec::new();
        let mut indices: Vec<u32> = Vec::new();
        let mut meshes = Vec::with_capacity(scene.meshes.len());
        for m in &scene.meshes {
            meshes.push(MeshRange { first_index: indices.len() as u32, index_count: m.indices.len() as u32, vertex_offset: vertices.len() as i32 });
            vertices.extend_from_slice(&m.vertices);
            indices.extend_from_slice(&m.indices);
        }
        let vbytes: &[u8] = bytemuck::cast_slice(&vertices);
        let ibytes: &[u8] = bytemuck::cast_slice(&indices);
        let (vb, ib) = if indices.is_empty() {
            (None, None)
        } else {
            (
                Some(gpu.upload_buffer("scene.vertices", vbytes, vk::BufferUsageFlags::VERTEX_BUFFER)?),
                Some(gpu.upload_buffer("scene.indices", ibytes, vk::BufferUsageFlags::INDEX_BUFFER)?),
            )
        };
        let defaults = Defaults {
            white: gpu.upload_texture("default.white", 1, 1, &[255; 4], false, false)?,
            flat_normal: gpu.upload_texture("default.flat_normal", 1, 1, &[128, 128, 255, 255], false, false)?,
            black: gpu.upload_texture("default.black", 1, 1, &[0, 0, 0, 255], false, false)?,
            sampler: Sampler::new(gpu, "default.sampler", sampler_info(&SamplerDesc::default()))?,
        };
        let material_data: Vec<GpuMaterial> = if scene.materials.is_empty() {
            vec![gpu_material(&Material::default(), use_maps)]
        } else {
            scene.materials.iter().map(|m| gpu_material(m, use_maps)).collect()
        };
        let materials = Buffer::with_data(gpu, "scene.materials", bytemuck::cast_slice(&material_data), vk::BufferUsageFlags::STORAGE_BUFFER)?;
        let point_clouds = scene.point_clouds.iter().filter(|c| !c.is_empty()).map(|c| PointCloudGpu::new(gpu, c)).collect::<GfxResult<Vec<_>>>()?;
        let point_bytes = point_clouds.iter().map(|c| c.count as u64 * std::mem::size_of::<GpuPoint>() as u64).sum::<u64>();
        let mut s = Self {
            point_clouds,
            vertices: vb,
            indices: ib,
            meshes,
            materials,
            material_data,
            material_textures: Vec::new(),
            material_sets: Vec::new(),
            pool: None,
            textures: HashMap::new(),
            samplers: HashMap::new(),
            defaults,
            bytes: (vbytes.len() + ibytes.len()) as u64 + point_bytes,
        };
        for i in 0..scene.textures.len() {
            s.upload_texture(gpu, scene, i)?;
        }
        s.rebind(gpu, scene, layout)?;
        Ok(s)
    }

    /// Uploads scene texture `index` (if its pixels are loaded) in every colour space a
    /// material uses it in, then refreshes the material bindings.
    pub fn texture_arrived(&mut self, gpu: &Gpu, scene: &Scene, index: usize, layout: vk::DescriptorSetLayout) -> GfxResult<()> {
        self.upload_texture(gpu, scene, index)?;
        self.rebind(gpu, scene, layout)
    }

    /// Scene texture `index` was removed (`Scene::remove_texture`; no material used it, so it
    /// has no image here): the later textures' images move down one index. The material sets
    /// keep their views.
    pub fn texture_removed(&mut self, index: usize) {
        let old = std::mem::take(&mut self.textures);
        self.textures = old.into_iter().filter(|((i, _), _)| *i != index).map(|((i, srgb), img)| ((if i > index { i - 1 } else { i }, srgb), img)).collect();
    }

    fn upload_texture(&mut self, gpu: &Gpu, scene: &Scene, index: usize) -> GfxResult<()> {
        let Some(Some(tex)) = scene.textures.get(index) else { return Ok(()) };
        for m in &scene.materials {
            for r in m.maps.iter().map(|(_, r)| r) {
                if r.texture != index || self.textures.contains_key(&(index, r.srgb)) {
                    continue;
                }
                let name = format!("texture.{}{}", tex.name, if r.srgb { ".srgb" } else { "" });
                let img = gpu.upload_texture(&name, tex.width, tex.height, &tex.rgba8, r.srgb, r.sampler.mipmaps)?;
                self.bytes += img.info.approx_bytes();
                self.textures.insert((index, r.srgb), img);
            }
        }
        Ok(())
    }

    /// Re-uploads the material table when a material's parameters changed (the developer UI's
    /// live edits): a fresh host-visible buffer, so frames in flight keep reading the old one
    /// (dropped into the deletion queue); no wait. Returns whether anything changed.
    pub fn update_materials(&mut self, gpu: &Gpu, scene: &Scene, use_maps: bool) -> GfxResult<bool> {
        let data: Vec<GpuMaterial> = if scene.materials.is_empty() {
            vec![gpu_material(&Material::default(), use_maps)]
        } else {
            scene.materials.iter().map(|m| gpu_material(m, use_maps)).collect()
        };
        if bytemuck::cast_slice::<GpuMaterial, u8>(&data) == bytemuck::cast_slice::<GpuMaterial, u8>(&self.material_data) {
            return Ok(false);
        }
        self.materials = Buffer::with_data(gpu, "scene.materials", bytemuck::cast_slice(&data), vk::BufferUsageFlags::STORAGE_BUFFER)?;
        self.material_data = data;
        Ok(true)
    }

    /// Rebuilds every material's descriptor set in a fresh pool (sets in use by frames in
    /// flight are never updated; the old pool is destroyed once those frames finish).
    pub fn rebind(&mut self, gpu: &Gpu, scene: &Scene, layout: vk::DescriptorSetLayout) -> GfxResult<()> {
        let mut all = Vec::with_capacity(scene.materials.len().max(1));
        let default = Material::default();
        let mats: Vec<&Material> = if scene.materials.is_empty() { vec![&default] } else { scene.materials.iter().collect() };
        for m in mats {
            let mm = &m.maps;
            let t = [
                self.binding_view(gpu, mm.base_color.as_ref(), Fallback::White)?,
                self.binding_view(gpu, mm.normal.as_ref(), Fallback::FlatNormal)?,
                self.binding_view(gpu, mm.metallic_roughness.as_ref(), Fallback::White)?,
                self.binding_view(gpu, mm.specular.as_ref(), Fallback::White)?,
                self.binding_view(gpu, mm.emissive.as_ref(), Fallback::Black)?,
                self.binding_view(gpu, mm.occlusion.as_ref(), Fallback::White)?,
                self.binding_view(gpu, mm.height.as_ref(), Fallback::White)?,
            ];
            all.push(t);
        }
        let pool = DescriptorPool::new(gpu, "scene.materials.pool", all.len() as u32, 7)?;
        let bindings = material_bindings();
        let mut sets = Vec::with_capacity(all.len());
        for t in &all {
            let images: Vec<(u32, vk::ImageView, vk::Sampler)> = bindings.iter().zip(t.iter()).map(|(&b, &(v, s))| (b, v, s)).collect();
            sets.push(pool.allocate_images(layout, &images)?);
        }
        self.material_textures = all;
        self.material_sets = sets;
        self.pool = Some(pool);
        Ok(())
    }

    fn binding_view(&mut self, gpu: &Gpu, r: Option<&TextureRef>, f: Fallback) -> GfxResult<(vk::ImageView, vk::Sampler)> {
        let fallback_view = match f {
            Fallback::White => self.defaults.white.view,
            Fallback::FlatNormal => self.defaults.flat_normal.view,
            Fallback::Black => self.defaults.black.view,
        };
        let (view, sampler) = self.binding_inner(gpu, r)?;
        Ok((view.unwrap_or(fallback_view), sampler))
    }

    fn binding_inner(&mut self, gpu: &Gpu, r: Option<&TextureRef>) -> GfxResult<(Option<vk::ImageView>, vk::Sampler)> {
        let default_sampler = self.defaults.sampler.raw;
        let Some(r) = r else { return Ok((None, default_sampler)) };
        let Some(view) = self.textures.get(&(r.texture, r.srgb)).map(|i| i.view) else { return Ok((None, default_sampler)) };
        if !self.samplers.contains_key(&r.sampler) {
            let s = Sampler::new(gpu, &format!("sampler{}", self.samplers.len()), sampler_info(&r.sampler))?;
            self.samplers.insert(r.sampler, s);
        }
        Ok((Some(view), self.samplers.get(&r.sampler).map(|s| s.raw).unwrap_or(default_sampler)))
    }

    /// Textures currently resident (for the UI / tests).
    pub fn texture_count(&self) -> usize {
        self.textures.len()
    }
}

#[derive(Clone, Copy)]
enum Fallback {
    White,
    FlatNormal,
    Black,
}

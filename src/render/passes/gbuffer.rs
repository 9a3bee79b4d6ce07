//! G-buffer pass: draws every visible mesh into depth (reverse-Z), octahedral normals, albedo,
//! material parameters and emissive. Positions are reconstructed from depth later.
#![deny(unsafe_code)]
use crate::graph::{Graph, Handle, Image, ImageDesc, PassId, SizeClass};
use crate::render::extract::Draw;
use crate::render::frame_buffers::FrameBuffers;
use crate::render::scene_gpu::SceneGpu;
use crate::render::gbuffer_layout::vertex_layout;
use crate::settings::GbufferSettings;
use crate::shaders::gen::{gbuffer_frag, gbuffer_vert};
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, GfxResult, Gpu, GraphicsDesc, PassKind, Pipeline};
use crate::gpu_types::DrawPush;

pub const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;
pub const NORMAL_FORMAT: vk::Format = vk::Format::R16G16_SFLOAT;
pub const ALBEDO_FORMAT: vk::Format = vk::Format::R8G8B8A8_SRGB;
pub const MATERIAL_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;
pub const EMISSIVE_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;
/// xyz: the surface's own motion since the previous frame (camera-relative world units;
/// TAA's per-object motion vectors).
pub const MOTION_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;
/// The G-buffer's colour targets in attachment order, for every pass that draws into it.
pub const COLOR_FORMATS: [vk::Format; 5] = [NORMAL_FORMAT, ALBEDO_FORMAT, MATERIAL_FORMAT, EMISSIVE_FORMAT, MOTION_FORMAT];

pub struct GbufferPass {
    /// Indexed by `variant(double_sided, wireframe)`.
    pipelines: Vec<Pipeline>,
}

pub struct GbufferInputs<'a> {
    pub scene: Option<&'a SceneGpu>,
    pub frame: &'a FrameBuffers,
    pub draws: &'a [Draw],
    /// `ParallaxSettings::push()`.
    pub parallax: [f32; 4],
}

pub struct GbufferOutputs {
    pub depth: Handle<Image>,
    pub normal: Handle<Image>,
    pub albedo: Handle<Image>,
    pub material: Handle<Image>,
    pub emissive: Handle<Image>,
    /// Per-object motion (`MOTION_FORMAT`), read by TAA.
    pub motion: Handle<Image>,
}

fn variant(double_sided: bool, wireframe: bool) -> usize {
    double_sided as usize | ((wireframe as usize) << 1)
}

impl GbufferPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        let (vertex_bindings, vertex_attributes) = vertex_layout();
        let wire_ok = gpu.device().features.fill_mode_non_solid;
        let mut pipelines = Vec::new();
        for v in 0..4 {
            let (double_sided, wire) = (v & 1 == 1, v & 2 == 2 && wire_ok);
            pipelines.push(Pipeline::graphics(
                gpu,
                &GraphicsDesc {
                    fragment: Some(shaders.get(gbuffer_frag::FILE)?),
                    vertex_bindings: vertex_bindings.clone(),
                    vertex_attributes: vertex_attributes.clone(),
                    polygon_mode: if wire { vk::PolygonMode::LINE } else { vk::PolygonMode::FILL },
                    cull_mode: if double_sided { vk::CullModeFlags::NONE } else { vk::CullModeFlags::BACK },
                    color_formats: COLOR_FORMATS.to_vec(),
                    depth_format: Some(DEPTH_FORMAT),
                    depth_test: true,
                    depth_write: true,
                    // Reverse-Z: nearer is greater.
                    depth_compare: vk::CompareOp::GREATER,
                    ..GraphicsDesc::new(
                        &format!("gbuffer.{}{}", if double_sided { "double_sided" } else { "culled" }, if wire { ".wire" } else { "" }),
                        shaders.get(gbuffer_vert::FILE)?,
                    )
                },
            )?);
        }
        Ok(Self { pipelines })
    }

    /// Layout of set 1 (material textures), for allocating material descriptor sets.
    pub fn material_layout(&self) -> vk::DescriptorSetLayout {
        self.pipelines[0].set_layout(gbuffer_frag::BASE_COLOR_MAP.set).unwrap_or_default()
    }

    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: GbufferInputs<'a>, s: &GbufferSettings) -> GbufferOutputs {
        let mut depth = g.create("gbuffer.depth", ImageDesc::new(DEPTH_FORMAT, SizeClass::FULL));
        let mut normal = g.create("gbuffer.normal", ImageDesc::new(NORMAL_FORMAT, SizeClass::FULL));
        let mut albedo = g.create("gbuffer.albedo", ImageDesc::new(ALBEDO_FORMAT, SizeClass::FULL));
        let mut material = g.create("gbuffer.material", ImageDesc::new(MATERIAL_FORMAT, SizeClass::FULL));
        let mut emissive = g.create("gbuffer.emissive", ImageDesc::new(EMISSIVE_FORMAT, SizeClass::FULL));
        let mut motion = g.create("gbuffer.motion", ImageDesc::new(MOTION_FORMAT, SizeClass::FULL));
        let draw = s.enabled;
        let parallax = i.parallax;
        g.pass(PassId::Gbuffer, PassKind::Graphics)
            .depth(&mut depth, Some(0.0))
            .color(&mut normal, Some([0.0, 0.0, 0.0, 0.0]))
            .color(&mut albedo, Some([0.0, 0.0, 0.0, 0.0]))
            .color(&mut material, Some([0.0, 0.0, 0.0, 1.0]))
            .color(&mut emissive, Some([0.0, 0.0, 0.0, 0.0]))
            .color(&mut motion, Some([0.0, 0.0, 0.0, 0.0]))
            .uniform(gbuffer_vert::FRAME, &i.frame.constants)
            .storage_buffer(gbuffer_vert::INSTANCES, &i.frame.instances)
            .storage_buffer(gbuffer_frag::MATERIALS, match i.scene { Some(s) => &s.materials, None => &i.frame.instances })
            .record(move |ctx| {
                let Some(scene) = i.scene.filter(|_| draw) else { return Ok(()) };
                let (Some(vb), Some(ib)) = (&scene.vertices, &scene.indices) else { return Ok(()) };
                let mut order: Vec<&Draw> = i.draws.iter().collect();
                order.sort_by_key(|d| variant(d.double_sided, d.wireframe));
                let mut bound = usize::MAX;
                for d in order {
                    let v = variant(d.double_sided, d.wireframe);
                    let p = &self.pipelines[v];
                    if v != bound {
                        ctx.bind(p)?;
                        ctx.rec.bind_vertex_buffer(vb);
                        ctx.rec.bind_index_buffer(ib);
                        bound = v;
                    }
                    let Some(range) = scene.meshes.get(d.mesh) else { continue };
                    let set = scene.material_sets[(d.material as usize).min(scene.material_sets.len() - 1)];
                    ctx.rec.bind_set(p, gbuffer_frag::BASE_COLOR_MAP.set, set);
                    let push = DrawPush { instance: d.instance, material: d.material, _pad: [0; 2], parallax };
                    ctx.rec.push_constants(p, bytemuck::bytes_of(&push))?;
                    ctx.rec.draw_indexed(range.index_count, range.first_index, range.vertex_offset);
                }
                Ok(())
            });
        GbufferOutputs { depth, normal, albedo, material, emissive, motion }
    }
}

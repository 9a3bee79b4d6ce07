//! Shadow pass: depth-only orthographic shadow map of the main directional light, with
//! constant + slope-scaled depth bias. The map is persistent: re-rendered only when its key
//! changes (or every frame with auto-refresh), as the original's static shadow map.
#![deny(unsafe_code)]
use crate::gpu_types::ShadowPush;
use crate::graph::{Graph, Handle, Image, PassId};
use crate::render::gbuffer_layout::position_layout;
use crate::render::scene_gpu::SceneGpu;
use crate::render::shadow_setup::ShadowFrame;
use crate::settings::ShadowSettings;
use crate::shaders::gen::shadow_vert as sh;
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, Buffer, GfxResult, Gpu, GraphicsDesc, PassKind, Pipeline};

pub const SHADOW_FORMAT: vk::Format = vk::Format::D32_SFLOAT;

pub struct ShadowPass {
    pipeline: Pipeline,
}

pub struct ShadowInputs<'a> {
    pub scene: &'a SceneGpu,
    pub frame: &'a ShadowFrame,
    /// Instances relative to the shadow origin (host-written this frame).
    pub instances: &'a Buffer,
}

impl ShadowPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        let (vertex_bindings, vertex_attributes) = position_layout();
        // Depth only, both faces (the default cull mode NONE): open meshes (planes,
        // single-sided glTF) must cast shadows too.
        let desc = GraphicsDesc {
            vertex_bindings,
            vertex_attributes,
            depth_format: Some(SHADOW_FORMAT),
            depth_test: true,
            depth_write: true,
            depth_compare: vk::CompareOp::LESS,
            depth_bias: true,
            ..GraphicsDesc::new("shadow", shaders.get(sh::FILE)?)
        };
        Ok(Self { pipeline: Pipeline::graphics(gpu, &desc)? })
    }

    /// Renders the map into `map` (cleared to the far plane).
    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: ShadowInputs<'a>, map: &mut Handle<Image>, s: &ShadowSettings) {
        let (bias_c, bias_s) = (s.bias_constant, s.bias_slope);
        g.pass(PassId::Shadow, PassKind::Graphics).depth(map, Some(1.0)).storage_buffer(sh::INSTANCES, i.instances).record(move |ctx| {
            let (Some(vb), Some(ib)) = (&i.scene.vertices, &i.scene.indices) else { return Ok(()) };
            ctx.bind(&self.pipeline)?;
            ctx.rec.set_depth_bias(bias_c, bias_s);
            ctx.rec.bind_vertex_buffer(vb);
            ctx.rec.bind_index_buffer(ib);
            // One atlas cell per cascade (or the static map) and per shadowed spot light.
            let side = i.frame.map_size.1;
            for (c, view_proj) in i.frame.cells.iter().enumerate() {
                ctx.rec.set_viewport_rect(c as u32 * side, 0, side, side);
                for &(mesh, instance) in &i.frame.draws {
                    let Some(range) = i.scene.meshes.get(mesh) else { continue };
                    let push = ShadowPush { light_view_proj: view_proj.to_cols_array_2d(), instance, _pad: [0; 3] };
                    ctx.rec.push_constants(&self.pipeline, bytemuck::bytes_of(&push))?;
                    ctx.rec.draw_indexed(range.index_count, range.first_index, range.vertex_offset);
                }
            }
            Ok(())
        });
    }
}

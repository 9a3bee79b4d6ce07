//! The ShadowMap tool's preview of the depth atlas (the static map or each cascade, then each
//! shadowed spot light's map): each cell as a `TILE`² grey tile of one RGBA8 image, side by
//! side, its depths stretched over the cell's own range (nearest white, farthest dark grey;
//! nothing drawn: dark blue). Two compute passes: the range of every cell, then the tiles.
//!
//! The image is the renderer's (`ShadowPreviewImage`, made when the tool first opens) and the
//! UI shows it as an egui user texture: the UI pass reads this frame's import of it by name
//! (`Graph::latest_import(IMPORT_NAME)`), so the graph orders these writes before that read;
//! the frame ends with it published (`AnyRead`) for frames whose UI shows it without a write.
#![deny(unsafe_code)]
use crate::gpu_types::ShadowPreviewPush;
use crate::graph::{Graph, Handle, Image, ImageDesc, ImportedImage, PassId, SizeClass};
use crate::render::cascade_setup::MAX_CASCADES;
use crate::render::shadow_setup::MAX_SPOT_SHADOWS;
use crate::shaders::gen::{shadow_preview_comp as sh, shadow_preview_range_comp as range_sh};
use crate::shaders::ShaderLibrary;
use crate::vk::{raw as vk, Access, GfxResult, Gpu, ImageInfo, PassKind, Pipeline, SamplerInfo};

/// A preview tile's side in pixels.
pub const TILE: u32 = 160;
/// Cells the preview shows at most (every cell the atlas can have).
pub const MAX_CELLS: u32 = (MAX_CASCADES + MAX_SPOT_SHADOWS) as u32;
pub const FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;
/// The preview image's name in the frame graph (the UI pass finds it by this name).
pub const IMPORT_NAME: &str = "shadow.preview";

pub struct ShadowPreviewPass {
    range: Pipeline,
    tiles: Pipeline,
}

pub struct ShadowPreviewInputs<'a> {
    /// The depth atlas: `cells` square cells of `side` texels side by side.
    pub map: &'a Handle<Image>,
    pub cells: u32,
    pub side: u32,
}

pub struct ShadowPreviewOutputs {
    pub preview: Handle<Image>,
}

/// The preview image the renderer keeps (one for its lifetime: the UI registers it once).
pub struct ShadowPreviewImage {
    pub image: crate::vk::Image,
    /// Whether frames write it (the tool is open: `Renderer::set_shadow_preview`).
    pub enabled: bool,
    /// Whether a frame has written it (before that its contents are undefined).
    pub written: bool,
    /// What each tile shows ("cascade 0", "spot light 2", ...), from the last frame that wrote it.
    pub labels: Vec<String>,
}

impl ShadowPreviewImage {
    pub fn new(gpu: &Gpu) -> GfxResult<Self> {
        // (TRANSFER_SRC: tests read it back.)
        let usage = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_SRC;
        let image = crate::vk::Image::new(gpu, IMPORT_NAME, ImageInfo::d2(FORMAT, TILE * MAX_CELLS, TILE, usage))?;
        Ok(Self { image, enabled: true, written: false, labels: Vec::new() })
    }

    /// This frame's import while frames write the preview (`enabled`): its contents discarded
    /// until a frame wrote it, else as the UI's fragment shader last sampled them.
    pub fn frame_import(&self) -> Option<crate::graph::ImageImport> {
        let stages = vk::PipelineStageFlags2::FRAGMENT_SHADER | vk::PipelineStageFlags2::COMPUTE_SHADER;
        self.enabled.then(|| ImportedImage::sampled_before(&self.image, self.written, stages))
    }
}

impl ShadowPreviewPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        Ok(Self {
            range: Pipeline::compute(gpu, "shadow.preview_range", &shaders.get(range_sh::FILE)?)?,
            tiles: Pipeline::compute(gpu, "shadow.preview", &shaders.get(sh::FILE)?)?,
        })
    }

    /// Writes `target`'s tiles from `i.map` and publishes it for the UI.
    /// (`target`: `ShadowPreviewImage::frame_import` of this frame.)
    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: ShadowPreviewInputs<'_>, target: crate::graph::ImageImport) -> ShadowPreviewOutputs {
        let cells = i.cells.min(MAX_CELLS);
        let push = ShadowPreviewPush { counts: [cells, i.side.max(1), TILE, MAX_CELLS] };
        let mut ranges = g.create("shadow.preview_ranges", ImageDesc::new(vk::Format::R32G32_SFLOAT, SizeClass::Absolute { width: MAX_CELLS, height: 1 }));
        let n = SamplerInfo::NEAREST_CLAMP;
        g.pass(PassId::ShadowPreviewRange, PassKind::Compute).sampled_with(range_sh::ATLAS, i.map, n).storage_write(range_sh::RANGES, &mut ranges).record(move |ctx| {
            ctx.bind(&self.range)?;
            ctx.rec.push_constants(&self.range, bytemuck::bytes_of(&push))?;
            // Cells past the last keep their (unread) contents undefined: no tile samples them.
            ctx.rec.dispatch(cells.max(1), 1, 1);
            Ok(())
        });
        let mut preview = g.import(IMPORT_NAME, target);
        g.pass(PassId::ShadowPreview, PassKind::Compute)
            .sampled_with(sh::ATLAS, i.map, n)
            .sampled_with(sh::RANGES, &ranges, n)
            .storage_write(sh::PREVIEW, &mut preview)
            .record(move |ctx| {
                ctx.bind(&self.tiles)?;
                ctx.rec.push_constants(&self.tiles, bytemuck::bytes_of(&push))?;
                ctx.rec.dispatch((TILE * MAX_CELLS).div_ceil(8), TILE.div_ceil(8), 1);
                Ok(())
            });
        g.export(&preview, Access::AnyRead);
        ShadowPreviewOutputs { preview }
    }
}

/// What each cell of `frame`'s atlas is, in order: the static map or the cascades of the
/// directional light, then the shadowed spot lights (named by their index among the lights).
pub fn cell_labels(frame: &crate::render::shadow_setup::ShadowFrame) -> Vec<String> {
    let c = &frame.constants;
    let directional = if c.camera_offset[3] >= 0.0 { (c.cascade[0] as usize).max(1) } else { 0 };
    let mut out = Vec::new();
    for k in 0..directional.min(frame.cells.len()) {
        out.push(if c.cascade[0] > 1.0 { format!("cascade {k}") } else { "sun map".to_string() });
    }
    for (k, &light) in c.spot_lights.iter().enumerate().filter(|(_, l)| **l >= 0.0) {
        if directional + k < frame.cells.len() {
            out.push(format!("spot light {}", light as i32));
        }
    }
    out
}

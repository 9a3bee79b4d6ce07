//! `build_frame`: the ONLY place passes are wired, top to bottom. Passes that the settings do
//! not need are simply not added; passes whose outputs nothing reads are culled by the graph.
#![deny(unsafe_code)]
use super::extract::FrameData;
use super::frame_buffers::FrameBuffers;
use super::passes::debug_view::{DebugViewInputs, DebugViewPass};
use super::passes::gbuffer::{GbufferInputs, GbufferPass};
use super::passes::lighting::{LightingInputs, LightingPass};
use super::passes::tonemap::{TonemapInputs, TonemapPass};
use super::scene_gpu::SceneGpu;
use crate::graph::{Graph, Handle, Image};
use crate::settings::{RenderSettings, View};

pub struct Passes {
    pub gbuffer: GbufferPass,
    pub lighting: LightingPass,
    pub tonemap: TonemapPass,
    pub debug_view: DebugViewPass,
}

pub struct FrameInputs<'a> {
    pub passes: &'a Passes,
    pub buffers: &'a FrameBuffers,
    pub data: &'a FrameData,
    pub scene: Option<&'a SceneGpu>,
    pub settings: &'a RenderSettings,
}

/// Records the frame's passes; the result is written into `target`.
pub fn build_frame<'a>(g: &mut Graph<'a>, i: FrameInputs<'a>, target: &mut Handle<Image>) {
    let p = i.passes;
    let gbuffer = p.gbuffer.add(g, GbufferInputs { scene: i.scene, frame: i.buffers, draws: &i.data.draws }, &i.settings.gbuffer);
    // Both consumers are declared; the graph culls whichever one does not reach `target`.
    let lit = p.lighting.add(g, LightingInputs { gbuffer: &gbuffer, frame: i.buffers });
    match i.settings.view {
        View::Final => p.tonemap.add(g, TonemapInputs { hdr: &lit.hdr }, target, &i.settings.tonemap),
        View::Xray(channel) => p.debug_view.add(
            g,
            DebugViewInputs { gbuffer: &gbuffer, frame: i.buffers, near: i.data.constants.camera[0], depth_range: i.settings.debug_depth_range.0 },
            channel,
            target,
        ),
    }
}

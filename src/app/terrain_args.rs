//! `--mode meshed|raymarch|cubes` for `voxen view terrain` / `voxen render terrain`: how the
//! streamed terrain is drawn (meshed chunks with GPU culling, or the window volume ray-marched
//! or drawn as cubes). Without the flag the terrain keeps its default (the ray-marched volume,
//! which the existing terrain goldens show).
#![deny(unsafe_code)]
use crate::scene::Scene;
use crate::settings::{RenderSettings, VoxelRenderMode};

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum TerrainMode {
    /// Greedy-meshed chunks: packed quads, GPU frustum culling, one multi-draw-indirect.
    Meshed,
    /// The window volume, ray-marched (first hit into the G-buffer).
    Raymarch,
    /// The window volume as geometry-shader cubes.
    Cubes,
}

#[derive(clap::Args, Debug, Clone, Default)]
pub struct TerrainArgs {
    /// How the terrain is drawn (terrain scene only): meshed, raymarch (default), cubes. `view
    /// model.vox --mode meshed` opens a MagicaVoxel file as an editable meshed world.
    #[arg(long = "mode", value_enum)]
    pub mode: Option<TerrainMode>,
}

impl TerrainArgs {
    /// Applies the mode to the scene's terrain and the voxel settings; `--mode` on a scene
    /// without a terrain is bad input (exit code 2).
    pub fn apply(&self, scene: &mut Scene, settings: &mut RenderSettings) -> anyhow::Result<()> {
        let Some(mode) = self.mode else { return Ok(()) };
        let Some(t) = scene.terrain.as_mut() else {
            return super::exit::bad_input(format!("--mode {mode:?}: only the terrain scene has a terrain mode (scene '{}' has no terrain)", scene.name).to_lowercase());
        };
        t.meshed = mode == TerrainMode::Meshed;
        match mode {
            TerrainMode::Meshed => {}
            TerrainMode::Raymarch => settings.voxel.mode = VoxelRenderMode::RayMarch,
            TerrainMode::Cubes => settings.voxel.mode = VoxelRenderMode::Cubes,
        }
        Ok(())
    }
}

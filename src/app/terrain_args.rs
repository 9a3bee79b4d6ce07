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
    /// Chunk LOD levels beyond the window for the meshed terrain (0 = off; default 3: chunks
    /// of 2x, 4x and 8x voxels out to --view-distance).
    #[arg(long = "lod", value_name = "LEVELS")]
    pub lod: Option<u32>,
    /// Voxels from the eye the meshed terrain's coarsest LOD ring reaches (default 4096).
    #[arg(long = "view-distance", value_name = "VOXELS")]
    pub view_distance: Option<u32>,
    /// Tints the meshed terrain's chunks by LOD level (level 0 unchanged, then red, green, blue).
    #[arg(long = "lod-tint")]
    pub lod_tint: bool,
}

/// LOD levels of `--mode meshed` when `--lod` is not given.
pub const DEFAULT_LOD_LEVELS: u32 = 3;

impl TerrainArgs {
    /// Applies the mode to the scene's terrain and the voxel settings; `--mode` on a scene
    /// without a terrain is bad input (exit code 2).
    pub fn apply(&self, scene: &mut Scene, settings: &mut RenderSettings) -> anyhow::Result<()> {
        let lod_given = self.lod.is_some() || self.view_distance.is_some() || self.lod_tint;
        let Some(mode) = self.mode else {
            if lod_given {
                return super::exit::bad_input("--lod, --view-distance and --lod-tint apply to --mode meshed (no --mode given)");
            }
            return Ok(());
        };
        let Some(t) = scene.terrain.as_mut() else {
            return super::exit::bad_input(format!("--mode {mode:?}: only the terrain scene has a terrain mode (scene '{}' has no terrain)", scene.name).to_lowercase());
        };
        t.meshed = mode == TerrainMode::Meshed;
        if lod_given && !t.meshed {
            return super::exit::bad_input(format!("--lod, --view-distance and --lod-tint apply to --mode meshed (not --mode {mode:?})").to_lowercase());
        }
        if t.meshed && t.world.is_none() {
            let levels = self.lod.unwrap_or(DEFAULT_LOD_LEVELS);
            let max = crate::render::terrain_lod::MAX_LEVELS;
            if levels > max {
                return super::exit::bad_input(format!("--lod {levels}: at most {max} levels (chunks of up to {}x voxels)", 1u32 << max));
            }
            t.lod.levels = levels;
            if let Some(v) = self.view_distance {
                if !(1..=1 << 20).contains(&v) {
                    return super::exit::bad_input(format!("--view-distance {v}: must be within 1..=1048576 voxels"));
                }
                t.lod.view_distance = v;
            }
            t.lod.tint = self.lod_tint;
        }
        match mode {
            TerrainMode::Meshed => {}
            TerrainMode::Raymarch => settings.voxel.mode = VoxelRenderMode::RayMarch,
            TerrainMode::Cubes => settings.voxel.mode = VoxelRenderMode::Cubes,
        }
        Ok(())
    }
}

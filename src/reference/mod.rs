//! Ground truth for the real-time passes: a CPU path tracer over the scene's triangles that
//! renders the same camera, lights, materials, sky and tone map as the engine
//! (`render::extract` feeds both), and outputs, as separate images, what the passes
//! approximate: the final image with exact visibility, ray-traced ambient occlusion and
//! stratified supersampling (ground truth for shadow maps/PCF/cascades, SSAO and FXAA), the
//! direct light alone, the AO term alone (same radius and exponent as SSAO) and one-bounce
//! diffuse indirect light (ground truth for GI). See DESIGN-NOTES ("Reference renderer").
//!
//! - `geometry`: triangles + BVH (obvhs CWBVH); `surface`: the G-buffer values of a hit;
//!   `parallax`: the exact view-ray hit of a height-mapped material (parallax ground truth);
//! - `shade`: CPU mirror of the lighting pass and the sky; `tonemap`: of the tonemap pass;
//! - `volumes`: the exact CPU DDA first hit on the scene's solid voxel volumes;
//!   `volume_composite`: the converged integral of projection-mode (accumulated) volumes;
//! - `integrate`: the per-pixel sampling loop; `output`: images, EXR/PNG files.
#![deny(unsafe_code)]
pub mod first_hit;
pub mod geometry;
pub mod integrate;
pub mod output;
pub mod parallax;
pub mod shade;
pub mod surface;
pub mod tonemap;
pub mod volume_composite;
pub mod volumes;

pub use integrate::{PixelAcc, Reference};
pub use output::ReferenceImages;

use crate::scene::Scene;
use crate::settings::RenderSettings;
use std::sync::atomic::AtomicBool;

/// Renders `spp` samples per pixel (stops early when `cancel` is set; `row_done` after each
/// image row of each sample).
pub fn render(scene: &Scene, settings: &RenderSettings, (w, h): (u32, u32), spp: u32, seed: u64, cancel: &AtomicBool, row_done: &(dyn Fn() + Sync)) -> ReferenceImages {
    let r = Reference::new(scene, settings, w, h, seed);
    let mut acc = vec![PixelAcc::default(); w as usize * h as usize];
    for _ in 0..spp.max(1) {
        if cancel.load(std::sync::atomic::Ordering::Relaxed) {
            break;
        }
        r.add_sample(&mut acc, cancel, row_done);
    }
    ReferenceImages::resolve(&r, &acc)
}

/// Renders without progress reporting or cancellation.
pub fn render_simple(scene: &Scene, settings: &RenderSettings, size: (u32, u32), spp: u32, seed: u64) -> ReferenceImages {
    render(scene, settings, size, spp, seed, &AtomicBool::new(false), &|| {})
}

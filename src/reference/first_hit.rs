//! The reference's per-pixel first hit along the camera rays through the pixel centres: the
//! distance from the eye of the nearest triangle (BVH) or solid voxel (the exact CPU DDA of
//! `volumes`), and whether it is a voxel (with that volume's voxel edge). The ground truth of
//! the ray march's first-hit depth (`quality::first_hit`, the `voxel.steps` metric).
#![deny(unsafe_code)]
use super::Reference;
use crate::scene::Scene;
use crate::settings::RenderSettings;
use glam::Mat4;
use rayon::prelude::*;

pub struct FirstHitImage {
    pub width: u32,
    pub height: u32,
    /// Eye distance of the first hit, row-major, y down; infinity where the ray sees nothing.
    pub distance: Vec<f32>,
    /// The hit volume's voxel edge where the first hit is a voxel, else 0 (a triangle or nothing).
    pub voxel: Vec<f32>,
    /// The camera-relative inverse view-projection the rays were made with (the engine's).
    pub inv_view_proj: Mat4,
}

impl FirstHitImage {
    pub fn render(scene: &Scene, settings: &RenderSettings, (width, height): (u32, u32)) -> Self {
        let r = Reference::new(scene, settings, width, height, 0);
        let hits: Vec<Option<(f32, Option<f32>)>> = (0..width as usize * height as usize).into_par_iter().map(|i| r.centre_hit(i as u32 % width, i as u32 / width)).collect();
        Self {
            width,
            height,
            distance: hits.iter().map(|h| h.map_or(f32::INFINITY, |h| h.0)).collect(),
            voxel: hits.iter().map(|h| h.and_then(|h| h.1).unwrap_or(0.0)).collect(),
            inv_view_proj: r.inv_view_proj(),
        }
    }

    /// Pixels whose first hit is a voxel.
    pub fn voxel_pixels(&self) -> usize {
        self.voxel.iter().filter(|&&v| v > 0.0).count()
    }
}

//! The point-cloud flags `voxen render` and `voxen view` share: how a `.ply` without faces
//! enters the scene (world splats by default, screen-size points, or a colour volume).
#![deny(unsafe_code)]
use crate::scene::{PlyAs, PointSize};

#[derive(clap::Args, Debug, Clone, Default)]
pub struct PointArgs {
    /// PLY point clouds as a colour volume of RES voxels along the longest side (occupancy +
    /// average colour per voxel) instead of splats.
    #[arg(long = "point-voxels", value_name = "RES", value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub point_voxels: Option<u32>,
    /// PLY point clouds as screen-space points PX pixels across.
    #[arg(long = "point-size", value_name = "PX", conflicts_with_all = ["point_voxels", "splat_size"], value_parser = parse_positive)]
    pub point_size: Option<f32>,
    /// PLY point clouds as world-space splats WORLD units across (default: from the point spacing).
    #[arg(long = "splat-size", value_name = "WORLD", conflicts_with = "point_voxels", value_parser = parse_positive)]
    pub splat_size: Option<f32>,
}

fn parse_positive(s: &str) -> Result<f32, String> {
    match s.parse::<f32>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("'{s}': expected a positive number")),
    }
}

impl PointArgs {
    pub fn mode(&self) -> PlyAs {
        match (self.point_voxels, self.point_size, self.splat_size) {
            (Some(res), _, _) => PlyAs::Voxels(res),
            (_, Some(px), _) => PlyAs::Points(Some(PointSize::Screen(px))),
            (_, _, Some(w)) => PlyAs::Points(Some(PointSize::World(w))),
            _ => PlyAs::Points(None),
        }
    }

    /// Makes the scene loaders use these flags for `.ply` files.
    pub fn apply(&self) {
        crate::scene::load::set_ply_mode(self.mode());
    }
}

//! The scalar-volume flags `voxen render` and `voxen view` share: projection mode, transfer
//! function (file or colour map), CT-style window / level, shading, pre-integration, step size
//! and clipping.
#![deny(unsafe_code)]
use crate::scene::transfer::{load_transfer_function, Colormap, TransferFunction, Window};
use crate::settings::{ScalarMode, VoxelRenderMode, VoxelRenderSettings};
use std::path::PathBuf;

#[derive(clap::Args, Debug, Clone, Default)]
pub struct VolumeArgs {
    /// Scalar volumes: iso (first hit, lit like meshes), composite (front-to-back through the
    /// transfer function), mip, minip (maximum / minimum intensity projection) or average
    /// (overrides the scalar part of --voxel-mode).
    #[arg(long = "scalar-mode", value_parser = ScalarMode::parse)]
    pub scalar_mode: Option<ScalarMode>,
    /// Transfer-function file (JSON: range, colors or colormap, opacity; see README).
    #[arg(long = "tf", conflicts_with = "colormap")]
    pub tf: Option<PathBuf>,
    /// Transfer-function colours from a built-in map: viridis, magma, inferno, plasma, cividis,
    /// gray, coolwarm (opacity from the default ramp).
    #[arg(long, value_parser = Colormap::parse)]
    pub colormap: Option<Colormap>,
    /// CT-style window width (normalised data units 0..1) mapped onto the transfer function.
    #[arg(long, requires = "level", allow_negative_numbers = true)]
    pub window: Option<f32>,
    /// Window level (centre, normalised data units).
    #[arg(long, requires = "window", allow_negative_numbers = true)]
    pub level: Option<f32>,
    /// Composite mode: gradient Blinn-Phong shading by the main directional light.
    #[arg(long)]
    pub shading: bool,
    /// Composite mode: pre-integrated transfer function (accurate at large steps).
    #[arg(long)]
    pub preintegrated: bool,
    /// Projection sample spacing in voxels (default 0.5).
    #[arg(long)]
    pub step: Option<f32>,
    /// Composite mode: opacity per voxel of travel where the transfer function is opaque
    /// (scales it; default 0.25).
    #[arg(long)]
    pub opacity: Option<f32>,
    /// Iso value (normalised data units) of the iso surface and of the cubes (default 0.25).
    #[arg(long)]
    pub iso: Option<f32>,
    /// Clip box x0,y0,z0,x1,y1,z1 in volume-normalised coordinates (0..1): what is kept.
    #[arg(long = "clip-box", value_parser = parse_clip_box, allow_negative_numbers = true)]
    pub clip_box: Option<[f32; 6]>,
    /// Clip plane nx,ny,nz,d (volume-normalised): keeps the points with n·p >= d.
    #[arg(long = "clip-plane", value_parser = parse_clip_plane, allow_negative_numbers = true)]
    pub clip_plane: Option<[f32; 4]>,
}

fn floats<const N: usize>(s: &str, what: &str) -> Result<[f32; N], String> {
    let v: Vec<f32> = s.split(',').map(|x| x.trim().parse::<f32>().map_err(|_| format!("{what} '{s}': '{x}' is not a number"))).collect::<Result<_, _>>()?;
    let a: [f32; N] = v.try_into().map_err(|v: Vec<f32>| format!("{what} '{s}': {} numbers, expected {N}", v.len()))?;
    if a.iter().any(|x| !x.is_finite()) {
        return Err(format!("{what} '{s}': numbers must be finite"));
    }
    Ok(a)
}

pub fn parse_clip_box(s: &str) -> Result<[f32; 6], String> {
    let b = floats::<6>(s, "clip box")?;
    if (0..3).any(|k| b[k] >= b[k + 3]) || b.iter().any(|&x| !(0.0..=1.0).contains(&x)) {
        return Err(format!("clip box '{s}': expected 0 <= min < max <= 1 on each axis"));
    }
    Ok(b)
}

pub fn parse_clip_plane(s: &str) -> Result<[f32; 4], String> {
    let p = floats::<4>(s, "clip plane")?;
    if p[..3].iter().all(|&x| x == 0.0) {
        return Err(format!("clip plane '{s}': the normal must not be zero"));
    }
    Ok(p)
}

impl VolumeArgs {
    /// Applies the flags to `v` (a scalar mode other than iso also selects the ray march);
    /// a bad window / step is bad input (exit 2).
    pub fn apply(&self, v: &mut VoxelRenderSettings) -> anyhow::Result<()> {
        if let Some(m) = self.scalar_mode {
            v.scalar = m;
            if v.mode == VoxelRenderMode::Off || m.is_projection() {
                v.mode = VoxelRenderMode::RayMarch;
            }
        }
        if let (Some(width), Some(level)) = (self.window, self.level) {
            if !(width.is_finite() && width > 0.0 && level.is_finite()) {
                return crate::app::exit::bad_input(format!("--window {width} --level {level}: the width must be positive and both finite"));
            }
            v.window = Some(Window { width, level });
        }
        if let Some(step) = self.step {
            if !(step.is_finite() && (1.0 / 256.0..=64.0).contains(&step)) {
                return crate::app::exit::bad_input(format!("--step {step}: must be within 1/256..=64 voxels"));
            }
            v.step_size = step;
        }
        if let Some(o) = self.opacity {
            if !(0.0..=1.0).contains(&o) {
                return crate::app::exit::bad_input(format!("--opacity {o}: must be within 0..=1"));
            }
            v.max_opacity = o;
        }
        if let Some(iso) = self.iso {
            if !(0.0..=1.0).contains(&iso) {
                return crate::app::exit::bad_input(format!("--iso {iso}: must be within 0..=1"));
            }
            v.iso = iso;
        }
        if self.colormap.is_some() {
            v.colormap = self.colormap;
        }
        v.shading |= self.shading;
        v.preintegrated |= self.preintegrated;
        if let Some(b) = self.clip_box {
            v.clip.box_min = [b[0], b[1], b[2]];
            v.clip.box_max = [b[3], b[4], b[5]];
        }
        if self.clip_plane.is_some() {
            v.clip.plane = self.clip_plane;
        }
        Ok(())
    }

    /// The `--tf` file, loaded (a `LoadError` naming the file and field: exit 2).
    pub fn transfer_function(&self) -> anyhow::Result<Option<TransferFunction>> {
        match &self.tf {
            Some(p) => Ok(Some(load_transfer_function(p)?)),
            None => Ok(None),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clip_arguments_parse_and_reject_bad_values() {
        assert_eq!(parse_clip_box("0,0,0,0.5,1,1"), Ok([0.0, 0.0, 0.0, 0.5, 1.0, 1.0]));
        assert!(parse_clip_box("0.5,0,0,0.5,1,1").unwrap_err().contains("min < max"));
        assert!(parse_clip_box("0,0,0,1,1").unwrap_err().contains("5 numbers"));
        assert!(parse_clip_box("0,0,0,1,1,x").unwrap_err().contains("'x'"));
        assert_eq!(parse_clip_plane("1,0,0,-0.5"), Ok([1.0, 0.0, 0.0, -0.5]));
        assert!(parse_clip_plane("0,0,0,1").unwrap_err().contains("zero"));
        assert!(parse_clip_plane("1,0,0,inf").unwrap_err().contains("finite"));
    }

    #[test]
    fn flags_set_the_voxel_settings() {
        let a = VolumeArgs { scalar_mode: Some(ScalarMode::Mip), colormap: Some(Colormap::Magma), window: Some(0.2), level: Some(0.4), shading: true, step: Some(2.0), ..Default::default() };
        let mut v = VoxelRenderSettings { mode: VoxelRenderMode::Cubes, ..Default::default() };
        a.apply(&mut v).expect("apply");
        assert_eq!((v.mode, v.scalar, v.colormap, v.step_size, v.shading), (VoxelRenderMode::RayMarch, ScalarMode::Mip, Some(Colormap::Magma), 2.0, true));
        assert_eq!(v.window, Some(Window { width: 0.2, level: 0.4 }));
        let bad = VolumeArgs { window: Some(0.0), level: Some(0.5), ..Default::default() };
        assert!(bad.apply(&mut v).is_err());
        let bad = VolumeArgs { step: Some(0.0), ..Default::default() };
        assert!(bad.apply(&mut v).is_err());
        let bad = VolumeArgs { opacity: Some(1.5), ..Default::default() };
        assert!(bad.apply(&mut v).is_err());
        let ok = VolumeArgs { opacity: Some(0.7), iso: Some(0.1), ..Default::default() };
        ok.apply(&mut v).expect("apply");
        assert_eq!((v.max_opacity, v.iso), (0.7, 0.1));
    }
}

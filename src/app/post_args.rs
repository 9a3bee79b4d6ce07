//! The look flags `voxen render` and `voxen view` share: quality preset, colour-grading LUT, sky.
#![deny(unsafe_code)]
use crate::settings::{PostAssets, Quality, RenderSettings, SkySource};
use std::path::PathBuf;

#[derive(clap::Args, Debug, Clone, Default)]
pub struct PostArgs {
    /// Quality preset: low, medium, high, ultra (default: the default settings).
    #[arg(long, value_parser = parse_quality)]
    pub quality: Option<Quality>,
    /// Colour-grading LUT: a 256x16 strip PNG (turns the LUT on).
    #[arg(long)]
    pub lut: Option<PathBuf>,
    /// Sky from an equirectangular PNG.
    #[arg(long = "sky-equirect", conflicts_with = "sky_cubemap")]
    pub sky_equirect: Option<PathBuf>,
    /// Sky from six cubemap faces: +X -X +Y -Y +Z -Z.
    #[arg(long = "sky-cubemap", num_args = 6, value_names = ["PX", "NX", "PY", "NY", "PZ", "NZ"])]
    pub sky_cubemap: Option<Vec<PathBuf>>,
    /// Global illumination: off, vct (voxel cone tracing over the scene's static meshes).
    #[arg(long, value_parser = parse_gi)]
    pub gi: Option<crate::settings::GiMode>,
}

pub fn parse_gi(s: &str) -> Result<crate::settings::GiMode, String> {
    crate::settings::GiMode::parse(s)
}

pub fn parse_quality(s: &str) -> Result<Quality, String> {
    Quality::parse(s)
}

impl PostArgs {
    /// The preset's settings (defaults without `--quality`), with the LUT on when one is named.
    pub fn settings(&self) -> RenderSettings {
        let mut s = self.quality.map(RenderSettings::preset).unwrap_or_default();
        s.tonemap.lut |= self.lut.is_some();
        if let Some(m) = self.gi {
            s.gi.mode = m;
        }
        s
    }

    /// The post assets (LUT, sky) the `--lut` / `--sky-*` flags name.
    pub fn assets(&self) -> PostAssets {
        let sky = match (&self.sky_equirect, &self.sky_cubemap) {
            (Some(p), _) => SkySource::Equirect(p.clone()),
            (None, Some(f)) if f.len() == 6 => SkySource::Cubemap(std::array::from_fn(|i| f[i].clone())),
            _ => SkySource::Procedural,
        };
        PostAssets { lut: self.lut.clone(), sky }
    }
}

//! The look flags `voxen render` and `voxen view` share: quality preset, colour-grading LUT, sky.
#![deny(unsafe_code)]
use crate::settings::{AaMode, PostAssets, Quality, RenderSettings, SkySource};
use std::path::PathBuf;

#[derive(clap::Args, Debug, Clone, Default)]
pub struct PostArgs {
    /// Quality preset: low, medium, high, ultra (default: the default settings).
    #[arg(long, value_parser = parse_quality, conflicts_with = "settings_file")]
    pub quality: Option<Quality>,
    /// Render settings from a TOML file (`voxen settings --print` writes one; missing keys keep
    /// their defaults). The other look flags apply on top of it.
    #[arg(long = "settings", value_name = "FILE")]
    pub settings_file: Option<PathBuf>,
    /// Colour-grading LUT: a 256x16 strip PNG (turns the LUT on).
    #[arg(long)]
    pub lut: Option<PathBuf>,
    /// Sky from an equirectangular PNG.
    #[arg(long = "sky-equirect", conflicts_with = "sky_cubemap")]
    pub sky_equirect: Option<PathBuf>,
    /// Sky from six cubemap faces: +X -X +Y -Y +Z -Z.
    #[arg(long = "sky-cubemap", num_args = 6, value_names = ["PX", "NX", "PY", "NY", "PZ", "NZ"])]
    pub sky_cubemap: Option<Vec<PathBuf>>,
    /// Image-based lighting from the sky (prefiltered specular + SH diffuse irradiance).
    #[arg(long)]
    pub ibl: bool,
    /// Anti-aliasing: off, fxaa (the default settings' choice) or taa.
    #[arg(long, value_parser = AaMode::parse)]
    pub aa: Option<AaMode>,
    /// Global illumination: off, vct (voxel cone tracing over the scene's static meshes), vct2 (with a second bounce).
    #[arg(long, value_parser = parse_gi)]
    pub gi: Option<crate::settings::GiMode>,
    /// Where GI's voxels are: bounded (one volume fitted to the scene) or clipmap (levels
    /// centred on the camera, for open scenes and the streamed terrain).
    #[arg(long = "gi-layout", value_parser = crate::settings::GiLayout::parse)]
    pub gi_layout: Option<crate::settings::GiLayout>,
}

pub fn parse_gi(s: &str) -> Result<crate::settings::GiMode, String> {
    crate::settings::GiMode::parse(s)
}

pub fn parse_quality(s: &str) -> Result<Quality, String> {
    Quality::parse(s)
}

impl PostArgs {
    /// The `--settings` file's settings, or the preset's (defaults without `--quality`), with
    /// the LUT on when one is named. A bad settings file is bad input (exit 2).
    pub fn settings(&self) -> anyhow::Result<RenderSettings> {
        let mut s = match &self.settings_file {
            Some(p) => crate::settings::file::load(p)?,
            None => self.quality.map(RenderSettings::preset).unwrap_or_default(),
        };
        s.tonemap.lut |= self.lut.is_some();
        s.ibl.enabled |= self.ibl;
        if let Some(m) = self.aa {
            s.set_aa_mode(m);
        }
        if let Some(m) = self.gi {
            s.gi.mode = m;
        }
        if let Some(l) = self.gi_layout {
            s.gi.layout = l;
        }
        Ok(s)
    }

    /// The view to render: `--view` unless it was left at "final" and a settings file names one.
    pub fn view(&self, flag: crate::settings::View, file: &RenderSettings) -> crate::settings::View {
        if self.settings_file.is_some() && flag == crate::settings::View::Final {
            file.view
        } else {
            flag
        }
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

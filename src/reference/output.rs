//! The reference's images: resolved per-pixel means, tone-mapped sRGB8 versions through the
//! engine's tone map, and HDR (OpenEXR, 32-bit float, through the `image` crate) files.
#![deny(unsafe_code)]
use super::integrate::{PixelAcc, Reference};
use super::tonemap::{linear_to_srgb, tonemap_srgb8};
use crate::settings::TonemapSettings;
use glam::Vec3;
use image::{Rgb32FImage, RgbImage};
use std::path::{Path, PathBuf};

pub struct ReferenceImages {
    pub width: u32,
    pub height: u32,
    /// Fewest samples any pixel got (all equal unless interrupted).
    pub spp: u32,
    /// The engine's final HDR image (before the tone map) with exact visibility, ray-traced AO
    /// and supersampling.
    pub final_hdr: Vec<Vec3>,
    /// Direct light only (exact visibility).
    pub direct: Vec<Vec3>,
    /// One-bounce diffuse indirect light.
    pub indirect: Vec<Vec3>,
    /// The second diffuse bounce's light alone (zeros unless the reference traced two).
    pub indirect2: Vec<Vec3>,
    /// Ambient occlusion term as SSAO defines it (visibility^strength; 1 where no geometry).
    pub ao: Vec<f32>,
    /// Fraction of the pixel's shadow-light-facing samples that see the shadow light (NaN
    /// where no sample faces it).
    pub sun_visibility: Vec<f32>,
    /// Fraction of the pixel's samples that hit geometry.
    pub coverage: Vec<f32>,
    pub tonemap: TonemapSettings,
}

impl ReferenceImages {
    pub fn resolve(r: &Reference, acc: &[PixelAcc]) -> Self {
        let strength = r.settings.ssao.strength.max(0.0);
        let mut out = Self {
            width: r.width,
            height: r.height,
            spp: acc.iter().map(|p| p.n).min().unwrap_or(0),
            final_hdr: Vec::with_capacity(acc.len()),
            direct: Vec::with_capacity(acc.len()),
            indirect: Vec::with_capacity(acc.len()),
            indirect2: Vec::with_capacity(acc.len()),
            ao: Vec::with_capacity(acc.len()),
            sun_visibility: Vec::with_capacity(acc.len()),
            coverage: Vec::with_capacity(acc.len()),
            tonemap: r.settings.tonemap,
        };
        for p in acc {
            let n = p.n.max(1) as f32;
            let ao = if p.geo > 0 { (p.ao_vis / p.geo as f32).powf(strength) } else { 1.0 };
            out.final_hdr.push(p.amb / n * ao + p.rest / n);
            out.direct.push(p.direct / n);
            out.indirect.push(p.indirect / n);
            out.indirect2.push(p.indirect2 / n);
            out.ao.push(ao);
            out.sun_visibility.push(if p.sun_facing > 0.0 { p.sun_lit / p.sun_facing } else { f32::NAN });
            out.coverage.push(p.geo as f32 / n);
        }
        out
    }

    /// The final image through the engine's tone map, as the engine's readback would hold it.
    /// The diffuse indirect light of `bounces` bounces (1, or 2 with `indirect2`).
    pub fn indirect_bounces(&self, bounces: u32) -> Vec<Vec3> {
        if bounces >= 2 {
            self.indirect.iter().zip(&self.indirect2).map(|(a, b)| *a + *b).collect()
        } else {
            self.indirect.clone()
        }
    }

    pub fn final_srgb8(&self) -> RgbImage {
        self.tonemapped(&self.final_hdr)
    }

    pub fn tonemapped(&self, hdr: &[Vec3]) -> RgbImage {
        let mut img = RgbImage::new(self.width, self.height);
        for (px, c) in img.pixels_mut().zip(hdr) {
            px.0 = tonemap_srgb8(*c, &self.tonemap);
        }
        img
    }

    /// A [0, 1] scalar image as sRGB-encoded grey (as the engine's xray views show AO).
    pub fn grey(&self, v: &[f32]) -> RgbImage {
        let mut img = RgbImage::new(self.width, self.height);
        for (px, x) in img.pixels_mut().zip(v) {
            let e = (linear_to_srgb(if x.is_finite() { x.clamp(0.0, 1.0) } else { 0.0 }) * 255.0 + 0.5) as u8;
            px.0 = [e, e, e];
        }
        img
    }

    fn exr(&self, path: &Path, data: &[Vec3]) -> image::ImageResult<()> {
        let mut img = Rgb32FImage::new(self.width, self.height);
        for (px, c) in img.pixels_mut().zip(data) {
            px.0 = c.to_array();
        }
        image::DynamicImage::ImageRgb32F(img).save(path)
    }

    /// Writes `<stem>.png` (final, tone-mapped) and `<stem>.exr` (final, HDR), plus
    /// `<stem>.{direct,indirect,ao}.{exr,png}`; returns the paths written.
    pub fn write(&self, png: &Path) -> anyhow::Result<Vec<PathBuf>> {
        use anyhow::Context;
        let stem = png.with_extension("");
        let with = |suffix: &str| PathBuf::from(format!("{}{suffix}", stem.display()));
        let mut written = Vec::new();
        let mut save_png = |img: RgbImage, p: PathBuf| -> anyhow::Result<()> {
            img.save(&p).with_context(|| format!("writing {}", p.display()))?;
            written.push(p);
            Ok(())
        };
        save_png(self.final_srgb8(), png.to_path_buf())?;
        save_png(self.tonemapped(&self.direct), with(".direct.png"))?;
        save_png(self.tonemapped(&self.indirect), with(".indirect.png"))?;
        save_png(self.grey(&self.ao), with(".ao.png"))?;
        let ao3: Vec<Vec3> = self.ao.iter().map(|&a| Vec3::splat(a)).collect();
        for (data, suffix) in [(&self.final_hdr, ".exr"), (&self.direct, ".direct.exr"), (&self.indirect, ".indirect.exr"), (&ao3, ".ao.exr")] {
            let p = with(suffix);
            self.exr(&p, data).with_context(|| format!("writing {}", p.display()))?;
            written.push(p);
        }
        Ok(written)
    }
}

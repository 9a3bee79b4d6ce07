//! Files of the post-processing chain: the colour-grading LUT (a 256x16 strip PNG, 16 slices of
//! 16x16, uploaded as a 16^3 3D texture) and the sky (six cubemap faces as a 6-layer array, or
//! one equirectangular image). CPU decoding with clear errors naming the file, and the GPU
//! images the renderer keeps.
#![deny(unsafe_code)]
use crate::scene::LoadError;
use crate::settings::{PostAssets, SkySource};
use crate::vk::{raw as vk, GfxError, Gpu, Image, ImageInfo};
use std::path::{Path, PathBuf};

/// Entries per LUT axis.
pub const LUT_SIZE: u32 = 16;

/// A 16^3 RGBA8 LUT, texel (r, g, b) at index r + 16 g + 256 b.
pub type LutTexels = Vec<u8>;

/// The identity LUT (entry i of an axis is i/15, exact in 8 bits: 17 i).
pub fn identity_lut() -> LutTexels {
    lut_from_fn(|c| c)
}

/// A LUT texel array from a colour function on [0, 1]^3.
pub fn lut_from_fn(f: impl Fn([f32; 3]) -> [f32; 3]) -> LutTexels {
    let n = LUT_SIZE as usize;
    let mut out = Vec::with_capacity(n * n * n * 4);
    for b in 0..n {
        for g in 0..n {
            for r in 0..n {
                let c = f([r as f32 / 15.0, g as f32 / 15.0, b as f32 / 15.0]);
                out.extend(c.map(|x| (x.clamp(0.0, 1.0) * 255.0 + 0.5) as u8));
                out.push(255);
            }
        }
    }
    out
}

/// The strip PNG layout of a LUT: 256x16, pixel (r + 16 b, g) holds the entry (r, g, b), the top
/// row is green 0 (the common colour-grading strip layout).
pub fn lut_to_strip(lut: &[u8]) -> image::RgbaImage {
    let n = LUT_SIZE;
    image::RgbaImage::from_fn(n * n, n, |x, y| {
        let (r, b, g) = (x % n, x / n, y);
        let i = ((r + n * g + n * n * b) * 4) as usize;
        image::Rgba([lut[i], lut[i + 1], lut[i + 2], 255])
    })
}

/// Reads a 256x16 strip LUT PNG.
pub fn load_lut(path: &Path) -> Result<LutTexels, LoadError> {
    let img = open_rgba(path, "LUT")?;
    let n = LUT_SIZE;
    if img.dimensions() != (n * n, n) {
        return Err(LoadError::Malformed {
            path: path.into(),
            reason: format!("LUT image is {}x{}, a strip LUT must be 256x16 (16 slices of 16x16)", img.width(), img.height()),
        });
    }
    let mut out = vec![0u8; (n * n * n * 4) as usize];
    for (x, y, p) in img.enumerate_pixels() {
        let (r, b, g) = (x % n, x / n, y);
        let i = ((r + n * g + n * n * b) * 4) as usize;
        out[i..i + 4].copy_from_slice(&[p[0], p[1], p[2], 255]);
    }
    Ok(out)
}

fn open_rgba(path: &Path, what: &str) -> Result<image::RgbaImage, LoadError> {
    if !path.is_file() {
        return Err(LoadError::NotFound { path: path.into() });
    }
    // the scene loaders' decoder: PNG/JPEG/TGA within the same memory limits
    let bytes = std::fs::read(path).map_err(|e| LoadError::Io { path: path.into(), source: e })?;
    crate::scene::load::decode_image_bytes(path, &bytes, None).map_err(|e| match e {
        LoadError::Malformed { path, reason } => LoadError::Malformed { path, reason: format!("cannot read the {what} image: {reason}") },
        e => e,
    })
}

/// How a loaded sky image is laid out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SkyKind {
    /// 6 layers: +X, -X, +Y, -Y, +Z, -Z.
    Cubemap,
    Equirect,
}

/// Decoded sky texels (sRGB RGBA8) and their layout.
pub struct SkyTexels {
    pub kind: SkyKind,
    pub width: u32,
    pub height: u32,
    pub layers: u32,
    pub rgba: Vec<u8>,
}

const MAX_SKY_SIDE: u32 = 8192;

pub fn load_sky(source: &SkySource) -> Result<Option<SkyTexels>, LoadError> {
    match source {
        SkySource::Procedural => Ok(None),
        SkySource::Equirect(path) => {
            let img = open_rgba(path, "sky")?;
            let (w, h) = img.dimensions();
            if w > MAX_SKY_SIDE || h > MAX_SKY_SIDE || w < 2 || h < 1 {
                return Err(LoadError::Malformed { path: path.clone(), reason: format!("equirectangular sky is {w}x{h}; it must be within 2x1..={MAX_SKY_SIDE}x{MAX_SKY_SIDE}") });
            }
            Ok(Some(SkyTexels { kind: SkyKind::Equirect, width: w, height: h, layers: 1, rgba: img.into_raw() }))
        }
        SkySource::Cubemap(faces) => {
            let mut rgba = Vec::new();
            let mut side = None;
            for path in faces {
                let img = open_rgba(path, "cubemap face")?;
                let (w, h) = img.dimensions();
                if w != h || w > MAX_SKY_SIDE {
                    return Err(LoadError::Malformed { path: path.clone(), reason: format!("cubemap face is {w}x{h}; faces must be square and at most {MAX_SKY_SIDE}") });
                }
                if let Some(s) = side.filter(|&s| s != w) {
                    let first: &PathBuf = &faces[0];
                    return Err(LoadError::Malformed { path: path.clone(), reason: format!("cubemap face is {w}x{w}, the first face {} is {s}x{s}", first.display()) });
                }
                side = Some(w);
                rgba.extend_from_slice(img.as_raw());
            }
            let s = side.unwrap_or(1);
            Ok(Some(SkyTexels { kind: SkyKind::Cubemap, width: s, height: s, layers: 6, rgba }))
        }
    }
}

/// GPU images of the post chain (owned by the renderer).
pub struct PostImages {
    pub lut: Image,
    pub sky: Option<(Image, SkyKind)>,
    /// Bumped whenever the images are replaced (the IBL maps are re-made from a new sky).
    pub generation: u64,
}

/// f32 in [0, 1] to IEEE half bits, rounded to nearest.
fn unit_to_f16(x: f32) -> u16 {
    let x = x.clamp(0.0, 1.0);
    if x < 6.103_515_6e-5 {
        return (x * 16_777_216.0).round() as u16; // subnormal: x / 2^-24
    }
    let bits = x.to_bits();
    let exp = ((bits >> 23) & 0xff) as i32 - 127 + 15;
    let man = bits & 0x7f_ffff;
    let h = ((exp as u32) << 10) | (man >> 13);
    // Round to nearest (a carry into the exponent is still the right value).
    (h + ((man >> 12) & 1)) as u16
}

/// Uploaded as RGBA16F (linear filtering of 8-bit texels is too coarse for an exact identity).
pub fn upload_lut(gpu: &Gpu, lut: &[u8]) -> Result<Image, GfxError> {
    let halfs: Vec<u16> = lut.iter().map(|&v| unit_to_f16(v as f32 / 255.0)).collect();
    gpu.upload_image("post.lut", ImageInfo::d3(vk::Format::R16G16B16A16_SFLOAT, [LUT_SIZE; 3], vk::ImageUsageFlags::SAMPLED), bytemuck::cast_slice(&halfs))
}

pub fn upload_sky(gpu: &Gpu, t: &SkyTexels) -> Result<Image, GfxError> {
    let mut info = ImageInfo::d2(vk::Format::R8G8B8A8_SRGB, t.width, t.height, vk::ImageUsageFlags::SAMPLED);
    info.layers = t.layers;
    gpu.upload_image("post.sky", info, &t.rgba)
}

impl PostImages {
    pub fn new(gpu: &Gpu) -> Result<Self, GfxError> {
        Ok(Self { lut: upload_lut(gpu, &identity_lut())?, sky: None, generation: 0 })
    }

    /// Replaces the LUT with `lut` (16^3 RGBA8 texels, e.g. from `load_lut`); on error the old
    /// one stays.
    pub fn set_lut(&mut self, gpu: &Gpu, lut: &[u8]) -> anyhow::Result<()> {
        anyhow::ensure!(lut.len() == (LUT_SIZE * LUT_SIZE * LUT_SIZE * 4) as usize, "LUT: {} bytes, a 16^3 RGBA8 LUT has {}", lut.len(), LUT_SIZE.pow(3) * 4);
        self.lut = upload_lut(gpu, lut)?;
        Ok(())
    }

    /// Loads every file of `assets` first, then replaces the images (nothing changes on error).
    pub fn load(&mut self, gpu: &Gpu, assets: &PostAssets) -> anyhow::Result<()> {
        let lut = match &assets.lut {
            Some(p) => load_lut(p)?,
            None => identity_lut(),
        };
        let sky = load_sky(&assets.sky)?;
        let lut = upload_lut(gpu, &lut)?;
        let sky = match sky {
            Some(t) => Some((upload_sky(gpu, &t)?, t.kind)),
            None => None,
        };
        self.lut = lut;
        self.sky = sky;
        self.generation += 1;
        Ok(())
    }
}

/// A graph import of an image left in SHADER_READ_ONLY_OPTIMAL by its upload.
pub fn sampled_import(img: &Image) -> crate::graph::ImageImport {
    crate::graph::ImportedImage::owned(img, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL, vk::PipelineStageFlags2::NONE, vk::AccessFlags2::NONE)
}

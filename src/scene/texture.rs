//! Decoded texture pixels and sampler descriptions (no GPU objects here).
#![deny(unsafe_code)]

/// RGBA8 pixels, row-major, top row first (glTF convention: uv (0,0) is the top-left texel).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TextureData {
    pub name: String,
    pub width: u32,
    pub height: u32,
    pub rgba8: Vec<u8>,
}

impl TextureData {
    /// `rgba8.len()` must be `width * height * 4`; returns `None` otherwise.
    pub fn new(name: impl Into<String>, width: u32, height: u32, rgba8: Vec<u8>) -> Option<Self> {
        let expected = (width as usize).checked_mul(height as usize)?.checked_mul(4)?;
        (rgba8.len() == expected && width > 0 && height > 0).then(|| Self { name: name.into(), width, height, rgba8 })
    }

    /// A 1×1 texture of one colour.
    pub fn solid(name: impl Into<String>, rgba: [u8; 4]) -> Self {
        Self { name: name.into(), width: 1, height: 1, rgba8: rgba.to_vec() }
    }

    /// Builds a texture by evaluating `f(x, y)` for every texel.
    pub fn from_fn(name: impl Into<String>, width: u32, height: u32, mut f: impl FnMut(u32, u32) -> [u8; 4]) -> Self {
        let mut rgba8 = Vec::with_capacity(width as usize * height as usize * 4);
        for y in 0..height {
            for x in 0..width {
                rgba8.extend_from_slice(&f(x, y));
            }
        }
        Self { name: name.into(), width, height, rgba8 }
    }

    /// Number of mip levels of a full chain down to 1×1.
    pub fn mip_levels(&self) -> u32 {
        32 - self.width.max(self.height).max(1).leading_zeros()
    }

    pub fn pixel(&self, x: u32, y: u32) -> Option<[u8; 4]> {
        if x >= self.width || y >= self.height {
            return None;
        }
        let i = (y as usize * self.width as usize + x as usize) * 4;
        let p = self.rgba8.get(i..i + 4)?;
        Some([p[0], p[1], p[2], p[3]])
    }
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Wrap {
    #[default]
    Repeat,
    ClampToEdge,
    MirroredRepeat,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Filter {
    Nearest,
    #[default]
    Linear,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SamplerDesc {
    pub wrap_u: Wrap,
    pub wrap_v: Wrap,
    pub mag: Filter,
    pub min: Filter,
    pub mip: Filter,
    /// Whether the texture should get (and the sampler use) a mip chain.
    pub mipmaps: bool,
}

impl Default for SamplerDesc {
    fn default() -> Self {
        Self { wrap_u: Wrap::Repeat, wrap_v: Wrap::Repeat, mag: Filter::Linear, min: Filter::Linear, mip: Filter::Linear, mipmaps: true }
    }
}

/// A material's use of a texture.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TextureRef {
    /// Index into `Scene::textures`.
    pub texture: usize,
    pub sampler: SamplerDesc,
    /// Which UV set; only set 0 is stored in `Vertex`, so renderers treat other sets as 0.
    pub tex_coord: u32,
    /// Colour data (base colour, emissive): sample as sRGB. Otherwise linear data.
    pub srgb: bool,
}

impl TextureRef {
    pub fn new(texture: usize, srgb: bool) -> Self {
        Self { texture, sampler: SamplerDesc::default(), tex_coord: 0, srgb }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn texture_basics() {
        assert!(TextureData::new("x", 2, 2, vec![0; 15]).is_none());
        let t = TextureData::from_fn("t", 4, 2, |x, y| [x as u8, y as u8, 0, 255]);
        assert_eq!(t.pixel(3, 1), Some([3, 1, 0, 255]));
        assert_eq!(t.pixel(4, 0), None);
        assert_eq!(t.mip_levels(), 3);
        assert_eq!(TextureData::solid("s", [1, 2, 3, 4]).mip_levels(), 1);
        assert!(SamplerDesc::default().mipmaps);
    }
}

//! Materials: glTF metallic-roughness parameters plus the original engine's Blinn-Phong ones.
#![deny(unsafe_code)]

use super::texture::TextureRef;

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum AlphaMode {
    #[default]
    Opaque,
    Mask {
        cutoff: f32,
    },
    Blend,
}

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MaterialMaps {
    pub base_color: Option<TextureRef>,
    pub normal: Option<TextureRef>,
    pub metallic_roughness: Option<TextureRef>,
    pub specular: Option<TextureRef>,
    pub emissive: Option<TextureRef>,
    pub occlusion: Option<TextureRef>,
    /// Height/depth map for (steep) parallax mapping; white = high.
    pub height: Option<TextureRef>,
    /// Opacity map (OBJ `map_d`), linear, red channel. Added beyond the brief.
    pub opacity: Option<TextureRef>,
}

impl MaterialMaps {
    /// All present maps, with a label.
    pub fn iter(&self) -> impl Iterator<Item = (&'static str, &TextureRef)> {
        [
            ("base_color", &self.base_color),
            ("normal", &self.normal),
            ("metallic_roughness", &self.metallic_roughness),
            ("specular", &self.specular),
            ("emissive", &self.emissive),
            ("occlusion", &self.occlusion),
            ("height", &self.height),
            ("opacity", &self.opacity),
        ]
        .into_iter()
        .filter_map(|(n, t)| t.as_ref().map(|t| (n, t)))
    }

    pub fn iter_mut(&mut self) -> impl Iterator<Item = &mut TextureRef> {
        [
            &mut self.base_color,
            &mut self.normal,
            &mut self.metallic_roughness,
            &mut self.specular,
            &mut self.emissive,
            &mut self.occlusion,
            &mut self.height,
            &mut self.opacity,
        ]
        .into_iter()
        .filter_map(|t| t.as_mut())
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub name: String,
    /// Linear RGBA; alpha is coverage/opacity.
    pub base_color: [f32; 4],
    pub metallic: f32,
    pub roughness: f32,
    /// Linear RGB, multiplied by `emissive_strength`.
    pub emissive: [f32; 3],
    pub emissive_strength: f32,
    // Blinn-Phong (original engine)
    pub ambient: [f32; 3],
    pub diffuse: [f32; 3],
    pub specular: [f32; 3],
    pub shininess: f32,
    pub normal_scale: f32,
    pub occlusion_strength: f32,
    /// Parallax depth scale in UV units.
    pub height_scale: f32,
    pub alpha_mode: AlphaMode,
    pub double_sided: bool,
    pub wireframe: bool,
    pub maps: MaterialMaps,
}

impl Default for Material {
    fn default() -> Self {
        Self {
            name: "default".into(),
            base_color: [1.0; 4],
            metallic: 0.0,
            roughness: 0.5,
            emissive: [0.0; 3],
            emissive_strength: 1.0,
            ambient: [1.0; 3],
            diffuse: [1.0; 3],
            specular: [0.5; 3],
            shininess: 32.0,
            normal_scale: 1.0,
            occlusion_strength: 1.0,
            height_scale: 0.04,
            alpha_mode: AlphaMode::Opaque,
            double_sided: false,
            wireframe: false,
            maps: MaterialMaps::default(),
        }
    }
}

/// Blinn-Phong exponent equivalent to a GGX/Beckmann roughness: `2/r^4 - 2`, clamped to [1, 1024].
pub fn shininess_from_roughness(roughness: f32) -> f32 {
    let r = if roughness.is_finite() { roughness.clamp(1e-3, 1.0) } else { 1.0 };
    (2.0 / r.powi(4) - 2.0).clamp(1.0, 1024.0)
}

/// Inverse of [`shininess_from_roughness`]: `r = (2/(n+2))^(1/4)`.
pub fn roughness_from_shininess(shininess: f32) -> f32 {
    let n = if shininess.is_finite() { shininess.max(0.0) } else { 32.0 };
    (2.0 / (n + 2.0)).powf(0.25).clamp(0.0, 1.0)
}

impl Material {
    pub fn named(name: impl Into<String>) -> Self {
        Self { name: name.into(), ..Default::default() }
    }

    /// Fills the Blinn-Phong parameters from the PBR ones:
    /// ambient = diffuse = base_color.rgb, specular = F0 = mix(0.04, base_color.rgb, metallic),
    /// shininess = 2/r^4 - 2 (clamped to [1, 1024]).
    pub fn derive_blinn_phong(&mut self) {
        let b = [self.base_color[0], self.base_color[1], self.base_color[2]];
        let m = if self.metallic.is_finite() { self.metallic.clamp(0.0, 1.0) } else { 0.0 };
        self.diffuse = b;
        self.ambient = b;
        self.specular = [0.04 + (b[0] - 0.04) * m, 0.04 + (b[1] - 0.04) * m, 0.04 + (b[2] - 0.04) * m];
        self.shininess = shininess_from_roughness(self.roughness);
    }

    /// Fills the PBR parameters from the Blinn-Phong ones (OBJ/MTL): base_color.rgb = diffuse,
    /// roughness from shininess, metallic 0.
    pub fn derive_pbr(&mut self) {
        self.base_color[0] = self.diffuse[0];
        self.base_color[1] = self.diffuse[1];
        self.base_color[2] = self.diffuse[2];
        self.metallic = 0.0;
        self.roughness = roughness_from_shininess(self.shininess);
    }

    pub fn is_blended(&self) -> bool {
        matches!(self.alpha_mode, AlphaMode::Blend)
    }

    /// Emitted radiance (emissive × strength).
    pub fn emission(&self) -> [f32; 3] {
        self.emissive.map(|c| c * self.emissive_strength)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn defaults_and_derivation() {
        let m = Material::default();
        assert_eq!(m.base_color, [1.0; 4]);
        assert_eq!(m.roughness, 0.5);
        assert_eq!(m.shininess, 32.0);
        assert_eq!(shininess_from_roughness(1.0), 1.0);
        assert_eq!(shininess_from_roughness(0.0), 1024.0);
        assert!((shininess_from_roughness(0.5) - 30.0).abs() < 1e-4);
        assert_eq!(shininess_from_roughness(f32::NAN), 1.0);
        let mut p = Material { base_color: [1.0, 0.0, 0.0, 1.0], metallic: 1.0, roughness: 0.5, ..Default::default() };
        p.derive_blinn_phong();
        assert_eq!(p.diffuse, [1.0, 0.0, 0.0]);
        assert!((p.specular[0] - 1.0).abs() < 1e-6);
        assert!((roughness_from_shininess(30.0) - 0.5).abs() < 1e-4);
    }
}

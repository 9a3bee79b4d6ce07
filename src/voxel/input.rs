//! Mesh input for the voxelizer, from the engine's scenes (glTF, GLB, OBJ through `scene::load`).
//!
//! The engine's scene meshes (positions + u32 indices + uv + an RGBA8 base-colour texture) map
//! onto [`VoxelizeInput`] one to one; textures are shared through `Arc`.

use crate::scene::{load_scene_blocking, LoadError, Scene};
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

/// Straight RGBA8 texture, rows top to bottom (uv (0,0) = first texel, v down like glTF).
#[derive(Clone, Debug, PartialEq)]
pub struct TextureRgba8 {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<u8>,
}

impl TextureRgba8 {
    /// Nearest-texel sample with repeat wrapping. Returns white for an empty/invalid texture.
    pub fn sample(&self, uv: [f32; 2]) -> [u8; 4] {
        if self.width == 0 || self.height == 0 || self.pixels.len() < (self.width * self.height * 4) as usize {
            return [255; 4];
        }
        let wrap = |t: f32, n: u32| -> u32 {
            if !t.is_finite() {
                return 0;
            }
            let f = t - t.floor();
            ((f * n as f32) as u32).min(n - 1)
        };
        let x = wrap(uv[0], self.width);
        let y = wrap(uv[1], self.height);
        let i = ((y * self.width + x) * 4) as usize;
        [self.pixels[i], self.pixels[i + 1], self.pixels[i + 2], self.pixels[i + 3]]
    }
}

/// One triangle mesh with one material.
#[derive(Clone, Debug, Default)]
pub struct VoxelizeInput {
    pub positions: Vec<[f32; 3]>,
    /// Triangle list, three indices per triangle.
    pub indices: Vec<u32>,
    /// Per-vertex texture coordinates (same length as `positions`).
    pub uvs: Option<Vec<[f32; 2]>>,
    pub texture: Option<Arc<TextureRgba8>>,
    /// Linear multiplier of the texture (or the colour when there is no texture), 0..1.
    pub base_color: [f32; 4],
    /// Linear emitted radiance (the material's emissive colour x strength; zero: none), which
    /// GI injects as light (`render::gi`).
    pub emissive: [f32; 3],
}

#[derive(Debug, thiserror::Error)]
pub enum InputError {
    #[error(transparent)]
    Load(#[from] LoadError),
    #[error("mesh {mesh}: {message}")]
    Invalid { mesh: usize, message: String },
}

impl VoxelizeInput {
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }
    /// Checks index range, index count and uv length.
    pub fn validate(&self, mesh: usize) -> Result<(), InputError> {
        let bad = |m: String| InputError::Invalid { mesh, message: m };
        if !self.indices.len().is_multiple_of(3) {
            return Err(bad(format!("index count {} is not a multiple of 3", self.indices.len())));
        }
        if let Some((k, &i)) = self.indices.iter().enumerate().find(|(_, &i)| i as usize >= self.positions.len()) {
            return Err(bad(format!("index #{k} = {i} out of range ({} positions)", self.positions.len())));
        }
        if let Some(uv) = &self.uvs {
            if uv.len() != self.positions.len() {
                return Err(bad(format!("{} uvs for {} positions", uv.len(), self.positions.len())));
            }
        }
        Ok(())
    }
    /// Bounds of the referenced, finite positions.
    pub fn bounds(inputs: &[VoxelizeInput]) -> Option<([f32; 3], [f32; 3])> {
        let mut lo = [f32::INFINITY; 3];
        let mut hi = [f32::NEG_INFINITY; 3];
        let mut any = false;
        for m in inputs {
            for &i in &m.indices {
                if let Some(p) = m.positions.get(i as usize) {
                    if p.iter().all(|x| x.is_finite()) {
                        any = true;
                        for k in 0..3 {
                            lo[k] = lo[k].min(p[k]);
                            hi[k] = hi[k].max(p[k]);
                        }
                    }
                }
            }
        }
        any.then_some((lo, hi))
    }
}

/// Voxelizer input from a loaded scene: one input per drawn mesh instance, with its world
/// transform applied (in f64, then f32), and the material's base-colour texture and factor.
/// Textures still streaming (`None`) voxelize with the factor alone.
pub fn from_scene(scene: &Scene) -> Vec<VoxelizeInput> {
    let mut textures: HashMap<usize, Arc<TextureRgba8>> = HashMap::new();
    let mut out = Vec::new();
    for inst in scene.instances() {
        let Some(mesh) = scene.meshes.get(inst.mesh) else { continue };
        let positions: Vec<[f32; 3]> =
            mesh.vertices.iter().map(|v| inst.world.transform_point3(glam::DVec3::from(v.position.map(f64::from))).as_vec3().to_array()).collect();
        let material = scene.materials.get(mesh.material);
        let base_color = material.map(|m| m.base_color).unwrap_or([1.0; 4]);
        let emissive = material.map(|m| m.emissive.map(|c| (c * m.emissive_strength).max(0.0))).filter(|e| e.iter().all(|c| c.is_finite())).unwrap_or([0.0; 3]);
        let texture = material.and_then(|m| m.maps.base_color.as_ref()).and_then(|r| {
            if let Some(t) = textures.get(&r.texture) {
                return Some(t.clone());
            }
            let data = scene.textures.get(r.texture)?.as_ref()?;
            let t = Arc::new(TextureRgba8 { width: data.width, height: data.height, pixels: data.rgba8.clone() });
            textures.insert(r.texture, t.clone());
            Some(t)
        });
        let uvs = texture.is_some().then(|| mesh.vertices.iter().map(|v| v.uv).collect());
        out.push(VoxelizeInput { positions, indices: mesh.indices.clone(), uvs, texture, base_color, emissive });
    }
    out
}

/// Loads `.obj` (+ MTL, `map_Kd`), `.gltf` or `.glb` with the engine's scene loaders (node
/// transforms, base-colour textures decoded) and converts it with [`from_scene`].
pub fn load_model(path: &Path) -> Result<Vec<VoxelizeInput>, InputError> {
    Ok(from_scene(&load_scene_blocking(path)?))
}

//! Mesh input for the voxelizer, and loaders (OBJ via tobj, glTF via gltf) into it.
//!
//! The engine's scene meshes (positions + u32 indices + uv + an RGBA8 base-colour texture) map
//! onto [`VoxelizeInput`] one to one; textures are shared through `Arc`.

use std::path::{Path, PathBuf};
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
}

#[derive(Debug, thiserror::Error)]
pub enum InputError {
    #[error("{path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{path}: OBJ: {message}")]
    Obj { path: PathBuf, message: String },
    #[error("{path}: glTF: {message}")]
    Gltf { path: PathBuf, message: String },
    #[error("{path}: texture: {message}")]
    Texture { path: PathBuf, message: String },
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

/// Loads an OBJ (triangulated) with its MTL diffuse colours and `map_Kd` textures (PNG/JPEG,
/// paths relative to the OBJ; each texture decoded once).
pub fn load_obj(path: &Path) -> Result<Vec<VoxelizeInput>, InputError> {
    let opts = tobj::LoadOptions { triangulate: true, single_index: true, ignore_points: true, ignore_lines: true };
    let (models, mats) =
        tobj::load_obj(path, &opts).map_err(|e| InputError::Obj { path: path.to_path_buf(), message: e.to_string() })?;
    let mats = mats.unwrap_or_default();
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut cache: std::collections::HashMap<PathBuf, Arc<TextureRgba8>> = std::collections::HashMap::new();
    let mut out = Vec::with_capacity(models.len());
    for m in models {
        let mesh = m.mesh;
        let positions: Vec<[f32; 3]> = mesh.positions.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        let uvs: Option<Vec<[f32; 2]>> = (mesh.texcoords.len() / 2 == positions.len() && !positions.is_empty())
            .then(|| mesh.texcoords.chunks_exact(2).map(|c| [c[0], 1.0 - c[1]]).collect());
        let mat = mesh.material_id.and_then(|i| mats.get(i));
        let base = mat.and_then(|m| m.diffuse).map(|d| [d[0], d[1], d[2], 1.0]).unwrap_or([1.0; 4]);
        let mut texture = None;
        if let (Some(name), true) = (mat.and_then(|m| m.diffuse_texture.as_ref()), uvs.is_some()) {
            let tp = dir.join(name.replace('\\', "/"));
            texture = Some(match cache.get(&tp) {
                Some(t) => t.clone(),
                None => {
                    let t = Arc::new(load_texture(&tp)?);
                    cache.insert(tp, t.clone());
                    t
                }
            });
        }
        out.push(VoxelizeInput { positions, indices: mesh.indices, uvs, texture, base_color: base });
    }
    Ok(out)
}

/// Decodes a PNG/JPEG file into RGBA8.
pub fn load_texture(path: &Path) -> Result<TextureRgba8, InputError> {
    let img = image::open(path).map_err(|e| InputError::Texture { path: path.to_path_buf(), message: e.to_string() })?;
    let rgba = img.to_rgba8();
    Ok(TextureRgba8 { width: rgba.width(), height: rgba.height(), pixels: rgba.into_raw() })
}

/// Loads every triangle primitive of the default scene of a glTF/GLB, node transforms applied,
/// with the base-colour texture (decoded by the gltf crate) and factor.
pub fn load_gltf(path: &Path) -> Result<Vec<VoxelizeInput>, InputError> {
    let err = |m: String| InputError::Gltf { path: path.to_path_buf(), message: m };
    let (doc, buffers, images) = gltf::import(path).map_err(|e| err(e.to_string()))?;
    let textures: Vec<Arc<TextureRgba8>> = images.iter().map(|im| Arc::new(to_rgba8(im))).collect();
    let mut out = Vec::new();
    let scene = doc.default_scene().or_else(|| doc.scenes().next()).ok_or_else(|| err("no scene".into()))?;
    let mut stack: Vec<(gltf::Node, [[f32; 4]; 4])> = scene.nodes().map(|n| (n, IDENTITY)).collect();
    while let Some((node, parent)) = stack.pop() {
        let world = mat_mul(parent, node.transform().matrix());
        if let Some(mesh) = node.mesh() {
            for prim in mesh.primitives() {
                if prim.mode() != gltf::mesh::Mode::Triangles {
                    continue;
                }
                let reader = prim.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
                let Some(pos) = reader.read_positions() else { continue };
                let positions: Vec<[f32; 3]> = pos.map(|p| transform(world, p)).collect();
                let indices: Vec<u32> = match reader.read_indices() {
                    Some(i) => i.into_u32().collect(),
                    None => (0..positions.len() as u32).collect(),
                };
                let pbr = prim.material().pbr_metallic_roughness();
                let (uvs, texture) = match pbr.base_color_texture() {
                    Some(info) => {
                        let uv = reader.read_tex_coords(info.tex_coord()).map(|t| t.into_f32().collect::<Vec<_>>());
                        let tex = textures.get(info.texture().source().index()).cloned();
                        (uv, tex)
                    }
                    None => (None, None),
                };
                out.push(VoxelizeInput { positions, indices, uvs, texture, base_color: pbr.base_color_factor() });
            }
        }
        for c in node.children() {
            stack.push((c, world));
        }
    }
    Ok(out)
}

/// Loads `.obj`, `.gltf` or `.glb` by extension.
pub fn load_model(path: &Path) -> Result<Vec<VoxelizeInput>, InputError> {
    match path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase()).as_deref() {
        Some("gltf") | Some("glb") => load_gltf(path),
        _ => load_obj(path),
    }
}

fn to_rgba8(im: &gltf::image::Data) -> TextureRgba8 {
    use gltf::image::Format;
    let n = (im.width * im.height) as usize;
    let mut px = Vec::with_capacity(n * 4);
    match im.format {
        Format::R8G8B8A8 => px.extend_from_slice(&im.pixels),
        Format::R8G8B8 => im.pixels.chunks_exact(3).for_each(|c| px.extend_from_slice(&[c[0], c[1], c[2], 255])),
        Format::R8G8 => im.pixels.chunks_exact(2).for_each(|c| px.extend_from_slice(&[c[0], c[0], c[0], c[1]])),
        Format::R8 => im.pixels.iter().for_each(|&c| px.extend_from_slice(&[c, c, c, 255])),
        _ => px.resize(n * 4, 255),
    }
    px.resize(n * 4, 255);
    TextureRgba8 { width: im.width, height: im.height, pixels: px }
}

const IDENTITY: [[f32; 4]; 4] = [[1., 0., 0., 0.], [0., 1., 0., 0.], [0., 0., 1., 0.], [0., 0., 0., 1.]];

/// Column-major 4×4 product `a * b`.
fn mat_mul(a: [[f32; 4]; 4], b: [[f32; 4]; 4]) -> [[f32; 4]; 4] {
    let mut r = [[0.0; 4]; 4];
    for c in 0..4 {
        for row in 0..4 {
            r[c][row] = (0..4).map(|k| a[k][row] * b[c][k]).sum();
        }
    }
    r
}

fn transform(m: [[f32; 4]; 4], p: [f32; 3]) -> [f32; 3] {
    let mut o = [0.0; 3];
    for (row, v) in o.iter_mut().enumerate() {
        *v = m[0][row] * p[0] + m[1][row] * p[1] + m[2][row] * p[2] + m[3][row];
    }
    o
}

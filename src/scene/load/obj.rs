//! Wavefront OBJ loader (tobj: triangulated, single index) with optional MTL. A missing or
//! broken MTL is a warning: the meshes get a default material.
#![deny(unsafe_code)]

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use glam::DAffine3;

use super::{LoadError, PendingTexture, TextureSource};
use crate::scene::material::{AlphaMode, Material};
use crate::scene::mesh::{generate_smooth_normals, generate_tangents, Mesh, Vertex};
use crate::scene::model::{Model, Node};
use crate::scene::scene::Scene;
use crate::scene::texture::TextureRef;

/// A parsed MTL map statement: file name plus the options we use (`-bm` bump multiplier).
#[derive(Debug, PartialEq)]
pub(crate) struct MapSpec {
    pub file: String,
    pub bump_multiplier: Option<f32>,
}

/// Splits `-opt args… file` into options and the file name (the last token; names with spaces
/// work when no options precede them).
pub(crate) fn parse_map(s: &str) -> Option<MapSpec> {
    let s = s.trim();
    if s.is_empty() {
        return None;
    }
    if !s.starts_with('-') {
        return Some(MapSpec { file: s.to_string(), bump_multiplier: None });
    }
    let toks: Vec<&str> = s.split_whitespace().collect();
    let mut bm = None;
    let mut i = 0;
    while i + 1 < toks.len() && toks[i].starts_with('-') {
        let n_args = match toks[i] {
            "-bm" => {
                bm = toks.get(i + 1).and_then(|x| x.parse().ok());
                1
            }
            "-o" | "-s" | "-t" => 3,
            "-mm" => 2,
            _ => 1,
        };
        i += 1 + n_args;
    }
    let file = toks.get(i..).map(|t| t.join(" ")).unwrap_or_default();
    (!file.is_empty()).then_some(MapSpec { file, bump_multiplier: bm })
}

struct Textures<'a> {
    /// The OBJ file (texture paths are relative to its folder).
    obj: &'a Path,
    by_path: HashMap<PathBuf, usize>,
    pending: Vec<PendingTexture>,
    /// The first texture path refused by the outside-path rule.
    refused: Option<String>,
}

impl Textures<'_> {
    fn get(&mut self, file: &str, srgb: bool) -> TextureRef {
        let written = file.replace('\\', "/");
        let p = match super::paths::resolve(self.obj, &written) {
            Ok(p) => p,
            Err(r) => {
                self.refused.get_or_insert(format!("texture {r}"));
                self.obj.with_file_name(&written)
            }
        };
        let next = self.by_path.len();
        let owner = self.obj.to_path_buf();
        let index = *self.by_path.entry(p.clone()).or_insert_with(|| {
            self.pending.push(PendingTexture { index: next, source: TextureSource::File(p), name: file.to_string(), owner });
            next
        });
        TextureRef::new(index, srgb)
    }
}

fn material(m: &tobj::Material, tex: &mut Textures) -> Material {
    let mut out = Material::named(if m.name.is_empty() { "material" } else { &m.name });
    if let Some(a) = m.ambient {
        out.ambient = a;
    }
    if let Some(d) = m.diffuse {
        out.diffuse = d;
    }
    if let Some(s) = m.specular {
        out.specular = s;
    }
    if let Some(e) = m.emissive {
        out.emissive = e;
    }
    if let Some(n) = m.shininess {
        out.shininess = if n.is_finite() { n.clamp(1.0, 1024.0) } else { 32.0 };
    }
    out.derive_pbr();
    let alpha = m.dissolve.filter(|d| d.is_finite()).unwrap_or(1.0).clamp(0.0, 1.0);
    out.base_color[3] = alpha;
    if alpha < 1.0 {
        out.alpha_mode = AlphaMode::Blend;
    }
    let map = |s: &Option<String>| s.as_deref().and_then(parse_map);
    if let Some(s) = map(&m.diffuse_texture) {
        out.maps.base_color = Some(tex.get(&s.file, true));
    }
    if let Some(s) = map(&m.specular_texture) {
        out.maps.specular = Some(tex.get(&s.file, false));
    }
    if let Some(s) = map(&m.normal_texture) {
        out.maps.normal = Some(tex.get(&s.file, false));
        if let Some(bm) = s.bump_multiplier {
            out.normal_scale = bm;
        }
    }
    if let Some(s) = map(&m.dissolve_texture) {
        out.maps.opacity = Some(tex.get(&s.file, false));
        if out.alpha_mode == AlphaMode::Opaque {
            out.alpha_mode = AlphaMode::Mask { cutoff: 0.5 };
        }
    }
    let unknown = |k: &str| m.unknown_param.get(k).and_then(|s| parse_map(s));
    if let Some(s) = unknown("map_Ke").or_else(|| unknown("map_ke")) {
        out.maps.emissive = Some(tex.get(&s.file, true));
        if out.emissive == [0.0; 3] {
            out.emissive = [1.0; 3];
        }
    }
    if let Some(s) = unknown("disp").or_else(|| unknown("map_disp")) {
        out.maps.height = Some(tex.get(&s.file, false));
    }
    if let Some(s) = unknown("norm").or_else(|| unknown("map_Kn")) {
        out.maps.normal = Some(tex.get(&s.file, false));
    }
    out
}

/// Loads an OBJ file and its MTL (if any).
pub fn load(path: &Path) -> Result<(Scene, Vec<PendingTexture>), LoadError> {
    if !path.is_file() {
        return Err(LoadError::NotFound { path: path.to_path_buf() });
    }
    let bytes = std::fs::read(path).map_err(|e| LoadError::io(path, e))?;
    load_bytes(path, &bytes)
}

/// Face (and line / point) indices must name an existing position, texture coordinate or
/// normal: 1..=count, or a negative index relative to those defined so far. tobj multiplies
/// them unchecked (found by fuzzing: a relative index before the first normal overflowed), so
/// they are checked here first, naming the line.
fn check_indices(path: &Path, bytes: &[u8]) -> Result<(), LoadError> {
    let text = String::from_utf8_lossy(bytes);
    let kind = |l: &str| match l.split_whitespace().next() {
        Some("v") => Some(0),
        Some("vt") => Some(1),
        Some("vn") => Some(2),
        _ => None,
    };
    let mut total = [0i64; 3];
    for l in text.lines() {
        if let Some(k) = kind(l) {
            total[k] += 1;
        }
    }
    const WHAT: [&str; 3] = ["position", "texture coordinate", "normal"];
    let mut so_far = [0i64; 3];
    for (n, l) in text.lines().enumerate() {
        let mut words = l.split_whitespace();
        match words.next() {
            Some("f" | "l" | "p") => {}
            _ => {
                if let Some(k) = kind(l) {
                    so_far[k] += 1;
                }
                continue;
            }
        }
        for vertex in words {
            for (k, idx) in vertex.split('/').enumerate().take(3) {
                let Ok(i) = idx.parse::<i64>() else { continue }; // empty or not a number: tobj reports it
                let bad = |why: String| LoadError::malformed(path, format!("line {}: {} index {i} {why}", n + 1, WHAT[k]));
                if i == 0 {
                    return Err(bad("(OBJ indices start at 1)".into()));
                }
                if i < 0 && so_far[k] + i < 0 {
                    return Err(bad(format!("refers before the first one ({} defined so far)", so_far[k])));
                }
                if i > total[k] {
                    return Err(bad(format!("is beyond the {} in the file", total[k])));
                }
            }
        }
    }
    Ok(())
}

/// Loads an OBJ held in memory; `path` names it in errors and anchors `mtllib` and texture
/// names (the fuzz targets call this).
pub fn load_bytes(path: &Path, bytes: &[u8]) -> Result<(Scene, Vec<PendingTexture>), LoadError> {
    check_indices(path, bytes)?;
    load_reader(path, &mut std::io::Cursor::new(bytes))
}

fn load_reader(path: &Path, reader: &mut impl std::io::BufRead) -> Result<(Scene, Vec<PendingTexture>), LoadError> {
    let opts = tobj::LoadOptions { triangulate: true, single_index: true, ignore_points: true, ignore_lines: true };
    // `mtllib` names are resolved here so that the outside-path rule applies to them too.
    let mtl_refused = std::cell::RefCell::new(None::<String>);
    let loaded = tobj::load_obj_buf(reader, &opts, |mtl: &Path| match super::paths::resolve(path, &mtl.to_string_lossy()) {
        Ok(full) => tobj::load_mtl(full),
        Err(r) => {
            mtl_refused.borrow_mut().get_or_insert(format!("mtllib {r}"));
            Err(tobj::LoadError::OpenFileFailed)
        }
    });
    if let Some(r) = mtl_refused.into_inner() {
        return Err(LoadError::malformed(path, r));
    }
    let (models, mats) = loaded.map_err(|e| match e {
        tobj::LoadError::OpenFileFailed => LoadError::NotFound { path: path.to_path_buf() },
        tobj::LoadError::ReadError => LoadError::Io { path: path.to_path_buf(), source: std::io::Error::other("read failed") },
        other => LoadError::malformed(path, format!("invalid OBJ: {other}")),
    })?;
    let mut tex = Textures { obj: path, by_path: HashMap::new(), pending: Vec::new(), refused: None };
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("obj").to_string();
    let mut scene = Scene::new(stem.clone());
    match mats {
        Ok(ms) => scene.materials = ms.iter().map(|m| material(m, &mut tex)).collect(),
        Err(e) => log::warn!("{}: no usable MTL ({e}); using a default material", path.display()),
    }
    if let Some(r) = tex.refused.take() {
        return Err(LoadError::malformed(path, r));
    }
    let default_material = scene.materials.len();
    let mut needs_default = false;
    let mut roots = Vec::new();
    for (mi, model) in models.iter().enumerate() {
        let m = &model.mesh;
        let n = m.positions.len() / 3;
        let ctx = format!("object {mi} '{}'", model.name);
        if n == 0 || m.indices.is_empty() {
            continue;
        }
        if u32::try_from(n).is_err() {
            return Err(LoadError::unsupported(path, format!("{ctx}: more than 2^32 vertices")));
        }
        let has_n = m.normals.len() == m.positions.len();
        let has_uv = m.texcoords.len() / 2 == n;
        let mut vertices: Vec<Vertex> = (0..n)
            .map(|i| Vertex {
                position: [m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]],
                normal: if has_n { [m.normals[3 * i], m.normals[3 * i + 1], m.normals[3 * i + 2]] } else { [0.0; 3] },
                // OBJ's v points up; glTF/Vulkan images have v = 0 at the top row
                uv: if has_uv { [m.texcoords[2 * i], 1.0 - m.texcoords[2 * i + 1]] } else { [0.0; 2] },
                tangent: [1.0, 0.0, 0.0, 1.0],
            })
            .collect();
        let indices = m.indices.clone();
        if indices.len() % 3 != 0 {
            return Err(LoadError::malformed(path, format!("{ctx}: {} indices after triangulation", indices.len())));
        }
        if let Some((i, v)) = indices.iter().enumerate().find(|(_, &v)| v as usize >= n) {
            return Err(LoadError::malformed(path, format!("{ctx}: index #{i} = {v} out of range (vertex count {n})")));
        }
        if !has_n {
            generate_smooth_normals(&mut vertices, &indices);
        }
        generate_tangents(&mut vertices, &indices);
        let material = match m.material_id {
            Some(id) if id < default_material => id,
            _ => {
                needs_default = true;
                default_material
            }
        };
        let name = if model.name.is_empty() { format!("object{mi}") } else { model.name.clone() };
        let mesh_index = scene.meshes.len();
        scene.meshes.push(Mesh::new(name.clone(), vertices, indices, material));
        roots.push(scene.nodes.len());
        scene.nodes.push(Node::new(name, DAffine3::IDENTITY).with_meshes(vec![mesh_index]));
    }
    if needs_default {
        scene.materials.push(Material::default());
    }
    scene.models.push(Model::new(stem, roots));
    scene.textures = vec![None; tex.pending.len()];
    Ok((scene, tex.pending))
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn map_options() {
        assert_eq!(parse_map("a b.png").map(|m| m.file), Some("a b.png".into()));
        let m = parse_map("-bm 0.5 -s 1 1 1 n.png");
        assert_eq!(m, Some(MapSpec { file: "n.png".into(), bump_multiplier: Some(0.5) }));
        assert_eq!(parse_map("  "), None);
        assert_eq!(parse_map("-bm"), Some(MapSpec { file: "-bm".into(), bump_multiplier: None }));
    }
}

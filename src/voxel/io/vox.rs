//! MagicaVoxel `.vox` import/export through the dot_vox crate. The chunk structure is checked
//! first (so truncated or corrupt files report the failing byte offset), then dot_vox parses.
//! Import keeps every model, the palette, the MATL materials, and the scene graph flattened
//! into model instances (translation + rotation, frame 0); [`VoxScene::flatten`] places all
//! instances into one brick map. Export splits a volume into ≤256³ models placed by transform
//! nodes.

use std::collections::HashMap;
use std::path::Path;

use super::{read_file, write_file, IoError};
use crate::voxel::bricks::BrickMap;
use crate::voxel::storage::{Voxel, VoxelRead, VoxelWrite};

#[derive(Clone, Debug, PartialEq)]
pub struct VoxModel {
    pub size: [u32; 3],
    /// (x, y, z, palette index 0..255)
    pub voxels: Vec<[u8; 4]>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct VoxInstance {
    pub model: usize,
    pub translation: [i32; 3],
    /// Row-major rotation matrix (entries −1, 0, 1).
    pub rotation: [[i32; 3]; 3],
}

#[derive(Clone, Debug, PartialEq)]
pub struct VoxMaterial {
    pub id: u32,
    pub properties: HashMap<String, String>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct VoxScene {
    pub models: Vec<VoxModel>,
    /// 256 RGBA entries; palette index `i` of a voxel maps to `palette[i]`.
    pub palette: Vec<[u8; 4]>,
    pub materials: Vec<VoxMaterial>,
    pub instances: Vec<VoxInstance>,
}

const IDENTITY: [[i32; 3]; 3] = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];

/// Checks the RIFF-like chunk layout of a `.vox` buffer.
fn check_chunks(path: &Path, b: &[u8]) -> Result<(), IoError> {
    if b.len() < 8 {
        return Err(IoError::format(path, b.len() as u64, "file too short for the .vox header (8 bytes)"));
    }
    if &b[0..4] != b"VOX " {
        return Err(IoError::format(path, 0, "not a MagicaVoxel file (magic is not \"VOX \")"));
    }
    let u32_at = |o: usize| -> Option<u32> { b.get(o..o + 4).map(|s| u32::from_le_bytes([s[0], s[1], s[2], s[3]])) };
    // walk chunks: id(4) content(4) children(4)
    fn walk(path: &Path, b: &[u8], mut o: usize, end: usize, depth: u32, u32_at: &dyn Fn(usize) -> Option<u32>) -> Result<(), IoError> {
        while o < end {
            if o + 12 > end {
                return Err(IoError::format(path, o as u64, format!("truncated chunk header ({} bytes left, 12 needed)", end - o)));
            }
            let id = &b[o..o + 4];
            if !id.iter().all(|c| c.is_ascii_graphic() || *c == b' ') {
                return Err(IoError::format(path, o as u64, "invalid chunk id"));
            }
            let content = u32_at(o + 4).unwrap_or(0) as usize;
            let children = u32_at(o + 8).unwrap_or(0) as usize;
            let body = o + 12;
            let total = content.checked_add(children).and_then(|t| t.checked_add(body));
            match total {
                Some(t) if t <= end => {
                    check_content(path, id, body, &b[body..body + content])?;
                    if children > 0 && depth < 4 {
                        walk(path, b, body + content, body + content + children, depth + 1, u32_at)?;
                    }
                    o = t;
                }
                _ => {
                    return Err(IoError::format(
                        path,
                        o as u64,
                        format!(
                            "truncated: chunk '{}' declares {} + {} bytes but only {} remain",
                            String::from_utf8_lossy(id),
                            content,
                            children,
                            end.saturating_sub(body)
                        ),
                    ))
                }
            }
        }
        Ok(())
    }
    if b.len() < 20 || &b[8..12] != b"MAIN" {
        return Err(IoError::format(path, 8, "missing MAIN chunk"));
    }
    walk(path, b, 8, b.len(), 0, &u32_at)
}

/// Counts inside the chunks dot_vox reads must fit the bytes present (a `XYZI` voxel count,
/// the `SIZE` triple, the palette): dot_vox would otherwise skip the chunk and give an empty
/// model.
fn check_content(path: &Path, id: &[u8], at: usize, c: &[u8]) -> Result<(), IoError> {
    let name = String::from_utf8_lossy(id);
    let u32_at = |o: usize| c.get(o..o + 4).map(|s| u32::from_le_bytes([s[0], s[1], s[2], s[3]]));
    match id {
        b"SIZE" => {
            if c.len() < 12 {
                return Err(IoError::format(path, at as u64, format!("truncated: chunk 'SIZE' has {} bytes, 12 needed", c.len())));
            }
            let s = [0, 4, 8].map(|o| u32_at(o).unwrap_or(0));
            if s.iter().any(|&d| d == 0 || d > MAX_MODEL_SIDE) {
                return Err(IoError::format(path, at as u64, format!("model size {}x{}x{} outside 1..={MAX_MODEL_SIDE} per side", s[0], s[1], s[2])));
            }
        }
        b"XYZI" => {
            let n = u32_at(0).ok_or_else(|| IoError::format(path, at as u64, format!("truncated: chunk 'XYZI' has {} bytes, 4 needed for the voxel count", c.len())))?;
            let need = 4 + n as u64 * 4;
            if need > c.len() as u64 {
                return Err(IoError::format(
                    path,
                    at as u64,
                    format!("truncated: chunk 'XYZI' declares {n} voxels ({need} bytes) but holds {} bytes", c.len()),
                ));
            }
        }
        b"RGBA" if c.len() < 1024 => {
            return Err(IoError::format(path, at as u64, format!("truncated: chunk '{name}' has {} bytes, 1024 needed for 256 colours", c.len())));
        }
        _ => {}
    }
    Ok(())
}

/// Most scene-graph node visits while flattening instances (shared nodes are expanded once per
/// path to them).
pub const MAX_SCENE_VISITS: usize = 1 << 20;

/// Largest model side in a `.vox` file (voxel coordinates are bytes).
pub const MAX_MODEL_SIDE: u32 = 256;
/// Largest accepted `|translation|` component of a scene-graph node (keeps every voxel
/// position, doubled, inside `i32`).
pub const MAX_TRANSLATION: i64 = 1 << 24;

fn parse_ints(s: &str) -> Option<Vec<i32>> {
    s.split_whitespace().map(|t| t.parse().ok()).collect()
}

fn rotation_matrix(byte: u8) -> [[i32; 3]; 3] {
    // bits 0-1: column of the non-zero entry in row 0, bits 2-3: row 1; bits 4-6: signs
    let c0 = (byte & 3) as usize;
    let c1 = ((byte >> 2) & 3) as usize;
    if c0 > 2 || c1 > 2 || c0 == c1 {
        return IDENTITY;
    }
    let c2 = 3 - c0 - c1;
    let mut m = [[0; 3]; 3];
    m[0][c0] = if byte & 16 != 0 { -1 } else { 1 };
    m[1][c1] = if byte & 32 != 0 { -1 } else { 1 };
    m[2][c2] = if byte & 64 != 0 { -1 } else { 1 };
    m
}

fn mat_mul(a: [[i32; 3]; 3], b: [[i32; 3]; 3]) -> [[i32; 3]; 3] {
    let mut r = [[0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    r
}
fn mat_vec(a: [[i32; 3]; 3], v: [i32; 3]) -> [i32; 3] {
    [0, 1, 2].map(|i| a[i][0] * v[0] + a[i][1] * v[1] + a[i][2] * v[2])
}

/// How many chunks with `id` the (already checked) chunk tree holds.
fn count_chunks(b: &[u8], id: &[u8; 4]) -> usize {
    fn walk(b: &[u8], mut o: usize, end: usize, depth: u32, id: &[u8; 4], n: &mut usize) {
        while o + 12 <= end {
            let u = |p: usize| u32::from_le_bytes([b[p], b[p + 1], b[p + 2], b[p + 3]]) as usize;
            let (content, children) = (u(o + 4), u(o + 8));
            if &b[o..o + 4] == id {
                *n += 1;
            }
            let body = o + 12;
            if children > 0 && depth < 4 {
                walk(b, body + content, body + content + children, depth + 1, id, n);
            }
            o = body + content + children;
        }
    }
    let mut n = 0;
    if b.len() >= 20 {
        walk(b, 8, b.len(), 0, id, &mut n);
    }
    n
}

impl VoxScene {
    pub fn from_bytes(path: &Path, bytes: &[u8]) -> Result<Self, IoError> {
        check_chunks(path, bytes)?;
        let data = dot_vox::load_bytes(bytes).map_err(|e| IoError::other(path, format!("invalid .vox: {e}")))?;
        let models: Vec<VoxModel> = data
            .models
            .iter()
            .map(|m| VoxModel { size: [m.size.x, m.size.y, m.size.z], voxels: m.voxels.iter().map(|v| [v.x, v.y, v.z, v.i]).collect() })
            .collect();
        for (mi, m) in models.iter().enumerate() {
            if m.size.iter().any(|&d| d == 0 || d > MAX_MODEL_SIDE) {
                return Err(IoError::field(path, "SIZE", format!("model {mi}: size {:?} outside 1..={MAX_MODEL_SIDE} per side", m.size)));
            }
            if let Some(v) = m.voxels.iter().find(|v| (0..3).any(|k| v[k] as u32 >= m.size[k])) {
                return Err(IoError::field(path, "XYZI", format!("model {mi}: voxel ({}, {}, {}) outside its size {:?}", v[0], v[1], v[2], m.size)));
            }
        }
        // dot_vox skips a chunk it cannot parse; every chunk voxen uses must have been parsed
        let declared = count_chunks(bytes, b"XYZI");
        if declared != models.len() {
            return Err(IoError::other(path, format!("truncated or corrupt: {declared} XYZI chunks but {} models parsed", models.len())));
        }
        let nodes = count_chunks(bytes, b"nTRN") + count_chunks(bytes, b"nGRP") + count_chunks(bytes, b"nSHP");
        if nodes != data.scenes.len() {
            return Err(IoError::other(path, format!("truncated or corrupt: {nodes} nTRN/nGRP/nSHP chunks but {} scene nodes parsed", data.scenes.len())));
        }
        let matl = count_chunks(bytes, b"MATL");
        if matl != data.materials.len() {
            return Err(IoError::other(path, format!("truncated or corrupt: {matl} MATL chunks but {} materials parsed", data.materials.len())));
        }
        let mut palette: Vec<[u8; 4]> = data.palette.iter().map(|c| [c.r, c.g, c.b, c.a]).collect();
        palette.resize(256, [0, 0, 0, 255]);
        let materials = data.materials.iter().map(|m| VoxMaterial { id: m.id, properties: m.properties.iter().map(|(k, v)| (k.clone(), v.clone())).collect() }).collect();
        let mut instances = Vec::new();
        if data.scenes.is_empty() {
            instances.extend((0..models.len()).map(|i| VoxInstance { model: i, translation: [0; 3], rotation: IDENTITY }));
        } else {
            // iterative traversal with a depth limit (cycles in corrupt files)
            let mut stack = vec![(0u32, [0i32; 3], IDENTITY, 0u32)];
            let mut visited = 0usize;
            while let Some((node, t, r, depth)) = stack.pop() {
                // a node shared by many groups is expanded for each: bound the work
                visited += 1;
                if visited > MAX_SCENE_VISITS {
                    return Err(IoError::field(path, "nGRP", format!("scene graph expands to more than {MAX_SCENE_VISITS} nodes")));
                }
                if depth > 64 {
                    return Err(IoError::field(path, "nTRN/nGRP", "scene graph deeper than 64 (cycle?)"));
                }
                let Some(n) = data.scenes.get(node as usize) else {
                    return Err(IoError::field(path, "scene node", format!("reference to missing node {node}")));
                };
                match n {
                    dot_vox::SceneNode::Transform { frames, child, .. } => {
                        let f = frames.first();
                        let lt = match f.and_then(|f| f.attributes.get("_t")) {
                            None => [0; 3],
                            Some(text) => match parse_ints(text).as_deref() {
                                Some(&[x, y, z]) => [x, y, z],
                                _ => return Err(IoError::field(path, "nTRN _t", format!("node {node}: translation '{text}' is not three 32-bit integers"))),
                            },
                        };
                        let lr = f.and_then(|f| f.attributes.get("_r")).and_then(|s| s.trim().parse::<u8>().ok()).map(rotation_matrix).unwrap_or(IDENTITY);
                        if lt.iter().any(|&c| (c as i64).abs() > MAX_TRANSLATION) {
                            return Err(IoError::field(path, "nTRN _t", format!("translation {lt:?} of node {node} exceeds ±{MAX_TRANSLATION}")));
                        }
                        let nt = mat_vec(r, lt);
                        let sum = [0, 1, 2].map(|k| t[k] as i64 + nt[k] as i64);
                        if sum.iter().any(|c| c.abs() > MAX_TRANSLATION) {
                            return Err(IoError::field(path, "nTRN _t", format!("accumulated translation {sum:?} at node {node} exceeds ±{MAX_TRANSLATION}")));
                        }
                        stack.push((*child, sum.map(|c| c as i32), mat_mul(r, lr), depth + 1));
                    }
                    dot_vox::SceneNode::Group { children, .. } => {
                        for c in children {
                            stack.push((*c, t, r, depth + 1));
                        }
                    }
                    dot_vox::SceneNode::Shape { models: sm, .. } => {
                        if let Some(m) = sm.first() {
                            if (m.model_id as usize) >= models.len() {
                                return Err(IoError::field(path, "nSHP", format!("model id {} out of range", m.model_id)));
                            }
                            instances.push(VoxInstance { model: m.model_id as usize, translation: t, rotation: r });
                        }
                    }
                }
            }
            instances.reverse();
        }
        Ok(VoxScene { models, palette, materials, instances })
    }

    /// World-space voxels of every instance `(position, palette index)`; later instances win.
    pub fn world_voxels(&self) -> Vec<([i32; 3], u8)> {
        let mut out = Vec::new();
        for inst in &self.instances {
            let Some(m) = self.models.get(inst.model) else { continue };
            for v in &m.voxels {
                // voxel centre relative to the model centre, doubled to stay integral
                let c2 = [0, 1, 2].map(|k| 2 * v[k] as i32 + 1 - m.size[k] as i32);
                let r = mat_vec(inst.rotation, c2);
                // world centre*2 = r + 2t; voxel = floor(centre)
                let p = [0, 1, 2].map(|k| (r[k] + 2 * inst.translation[k]).div_euclid(2));
                out.push((p, v[3]));
            }
        }
        out
    }

    /// [`VoxScene::flatten`] with the extent checked first: `Err` names the size when a side
    /// exceeds `max_side` or the voxel count `max_voxels` (before anything is allocated).
    pub fn flatten_checked(&self, max_side: u32, max_voxels: u64) -> Result<(BrickMap, [i32; 3]), String> {
        let d = self.extent();
        let total = d.iter().map(|&s| s as u64).product::<u64>();
        if d.iter().any(|&s| s > max_side) || total > max_voxels {
            return Err(format!("the models span {}x{}x{} voxels, more than {max_side} per side or {max_voxels} in all", d[0], d[1], d[2]));
        }
        Ok(self.flatten())
    }

    /// The size of the box holding every instance's voxels (1x1x1 when there are none).
    pub fn extent(&self) -> [u32; 3] {
        let mut lo = [i64::MAX; 3];
        let mut hi = [i64::MIN; 3];
        for inst in &self.instances {
            let Some(m) = self.models.get(inst.model) else { continue };
            if m.voxels.is_empty() {
                continue;
            }
            // the rotated model box around its centre, doubled (as world_voxels)
            let half = [0, 1, 2].map(|k| m.size[k] as i32);
            let r = mat_vec(inst.rotation, half).map(|c| c.abs());
            for k in 0..3 {
                let c = 2 * inst.translation[k] as i64;
                lo[k] = lo[k].min((c - r[k] as i64).div_euclid(2));
                hi[k] = hi[k].max((c + r[k] as i64).div_euclid(2));
            }
        }
        if lo[0] > hi[0] {
            return [1; 3];
        }
        [0, 1, 2].map(|k| (hi[k] - lo[k]).clamp(1, u32::MAX as i64) as u32)
    }

    /// All instances in one brick map; returns it with the world position of voxel (0,0,0).
    /// Memory grows with the voxels (sparse bricks); see [`VoxScene::flatten_checked`].
    pub fn flatten(&self) -> (BrickMap, [i32; 3]) {
        let w = self.world_voxels();
        if w.is_empty() {
            return (BrickMap::new([1, 1, 1]), [0; 3]);
        }
        let mut lo = [i32::MAX; 3];
        let mut hi = [i32::MIN; 3];
        for (p, _) in &w {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let dims = [0, 1, 2].map(|k| (hi[k] - lo[k] + 1) as u32);
        let mut map = BrickMap::new(dims);
        for (p, i) in w {
            let q = [0, 1, 2].map(|k| (p[k] - lo[k]) as u32);
            map.set(q, Voxel::from_rgba(self.palette[i as usize]));
        }
        (map, lo)
    }

    /// Builds a scene of ≤256³ models from any voxel volume (colours → palette; more than 255
    /// distinct colours are quantised to a 6×7×6 colour cube).
    pub fn from_volume(src: &dyn VoxelRead) -> Self {
        let mut colors: HashMap<[u8; 4], u8> = HashMap::new();
        let mut palette: Vec<[u8; 4]> = Vec::new();
        let mut overflow = false;
        src.for_each_occupied(&mut |_, v| {
            if !overflow && !colors.contains_key(&v.rgba) {
                if palette.len() == 255 {
                    overflow = true;
                } else {
                    colors.insert(v.rgba, palette.len() as u8);
                    palette.push(v.rgba);
                }
            }
        });
        if overflow {
            palette.clear();
            for r in 0..6u32 {
                for g in 0..7u32 {
                    for b in 0..6u32 {
                        palette.push([(r * 51) as u8, (g * 255 / 6) as u8, (b * 51) as u8, 255]);
                    }
                }
            }
        }
        let index = |c: [u8; 4]| -> u8 {
            if overflow {
                let r = (c[0] as u32 * 5 + 127) / 255;
                let g = (c[1] as u32 * 6 + 127) / 255;
                let b = (c[2] as u32 * 5 + 127) / 255;
                (r * 42 + g * 6 + b) as u8
            } else {
                colors.get(&c).copied().unwrap_or(0)
            }
        };
        let d = src.dims();
        let t = [0, 1, 2].map(|k| d[k].div_ceil(256));
        let mut tiles: HashMap<[u32; 3], Vec<[u8; 4]>> = HashMap::new();
        src.for_each_occupied(&mut |p, v| {
            let key = [p[0] / 256, p[1] / 256, p[2] / 256];
            tiles.entry(key).or_default().push([(p[0] % 256) as u8, (p[1] % 256) as u8, (p[2] % 256) as u8, index(v.rgba)]);
        });
        let mut keys: Vec<[u32; 3]> = tiles.keys().copied().collect();
        keys.sort();
        let mut models = Vec::new();
        let mut instances = Vec::new();
        for key in keys {
            let o = [0, 1, 2].map(|k| key[k] * 256);
            let size = [0, 1, 2].map(|k| (d[k] - o[k]).min(256));
            let _ = t;
            let mut voxels = tiles.remove(&key).unwrap_or_default();
            voxels.sort();
            instances.push(VoxInstance {
                model: models.len(),
                translation: [0, 1, 2].map(|k| (o[k] + size[k] / 2) as i32),
                rotation: IDENTITY,
            });
            models.push(VoxModel { size, voxels });
        }
        palette.resize(256, [0, 0, 0, 255]);
        VoxScene { models, palette, materials: Vec::new(), instances }
    }

    /// Serialises to `.vox` bytes (models, scene graph root → group → transforms → shapes,
    /// palette, materials, one layer).
    pub fn to_bytes(&self) -> Result<Vec<u8>, std::io::Error> {
        let models = self
            .models
            .iter()
            .map(|m| dot_vox::Model {
                size: dot_vox::Size { x: m.size[0], y: m.size[1], z: m.size[2] },
                voxels: m.voxels.iter().map(|v| dot_vox::Voxel { x: v[0], y: v[1], z: v[2], i: v[3] }).collect(),
            })
            .collect();
        let mut scenes = vec![
            dot_vox::SceneNode::Transform { attributes: Default::default(), frames: vec![dot_vox::Frame::new(Default::default())], child: 1, layer_id: 0 },
            dot_vox::SceneNode::Group { attributes: Default::default(), children: Vec::new() },
        ];
        let mut children = Vec::new();
        for inst in &self.instances {
            let tid = scenes.len() as u32;
            children.push(tid);
            let mut attrs = dot_vox::Dict::new();
            attrs.insert("_t".into(), format!("{} {} {}", inst.translation[0], inst.translation[1], inst.translation[2]));
            if inst.rotation != IDENTITY {
                attrs.insert("_r".into(), rotation_byte(inst.rotation).to_string());
            }
            scenes.push(dot_vox::SceneNode::Transform { attributes: Default::default(), frames: vec![dot_vox::Frame::new(attrs)], child: tid + 1, layer_id: 0 });
            scenes.push(dot_vox::SceneNode::Shape {
                attributes: Default::default(),
                models: vec![dot_vox::ShapeModel { model_id: inst.model as u32, attributes: Default::default() }],
            });
        }
        if let dot_vox::SceneNode::Group { children: c, .. } = &mut scenes[1] {
            *c = children;
        }
        let data = dot_vox::DotVoxData {
            version: 150,
            index_map: dot_vox::DEFAULT_INDEX_MAP.to_vec(),
            models,
            palette: self.palette.iter().map(|c| dot_vox::Color { r: c[0], g: c[1], b: c[2], a: c[3] }).collect(),
            materials: self.materials.iter().map(|m| dot_vox::Material { id: m.id, properties: m.properties.iter().map(|(k, v)| (k.clone(), v.clone())).collect() }).collect(),
            scenes,
            layers: vec![dot_vox::Layer { attributes: Default::default() }],
        };
        let mut out = Vec::new();
        data.write_vox(&mut out)?;
        Ok(out)
    }
}

fn rotation_byte(m: [[i32; 3]; 3]) -> u8 {
    let col = |r: usize| (0..3).find(|&c| m[r][c] != 0).unwrap_or(r);
    let (c0, c1, c2) = (col(0), col(1), col(2));
    let mut b = (c0 as u8) | ((c1 as u8) << 2);
    if m[0][c0] < 0 {
        b |= 16;
    }
    if m[1][c1] < 0 {
        b |= 32;
    }
    if m[2][c2] < 0 {
        b |= 64;
    }
    b
}

pub fn load_vox(path: &Path) -> Result<VoxScene, IoError> {
    let b = read_file(path)?;
    VoxScene::from_bytes(path, &b)
}

/// Loads a `.vox` file and flattens every instance into one brick map, refusing (before
/// allocating) a scene wider than `max_side` or larger than `max_voxels`. `render`, `view` and
/// `mesh` all load `.vox` files through this.
pub fn load_vox_volume(path: &Path, max_side: u32, max_voxels: u64) -> Result<(BrickMap, [i32; 3]), IoError> {
    let scene = load_vox(path)?;
    scene.flatten_checked(max_side, max_voxels).map_err(|m| IoError::other(path, m))
}

pub fn save_vox_scene(path: &Path, scene: &VoxScene) -> Result<(), IoError> {
    let b = scene.to_bytes().map_err(|e| IoError::Io { path: path.to_path_buf(), source: e })?;
    write_file(path, &b)
}

/// Writes any voxel volume as `.vox`.
pub fn save_vox(path: &Path, src: &dyn VoxelRead) -> Result<(), IoError> {
    save_vox_scene(path, &VoxScene::from_volume(src))
}

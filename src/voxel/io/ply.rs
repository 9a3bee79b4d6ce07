//! PLY point clouds and meshes (ASCII, binary little/big endian). Kept: the `vertex` element's
//! `x y z`, optional `red green blue [alpha]` (integers 0..255, or floats 0..1) and
//! `nx ny nz`, and the `face` element's `vertex_indices` (or `vertex_index`) lists, fanned into
//! triangles. Every other element (the scanner's `range_grid`, ...) and property is parsed and
//! skipped, lists included.

use std::path::Path;

use super::{read_file, IoError};
use crate::voxel::bricks::BrickMap;
use crate::voxel::storage::{Voxel, VoxelWrite};

#[derive(Clone, Debug, Default, PartialEq)]
pub struct PointCloud {
    pub positions: Vec<[f32; 3]>,
    pub colors: Option<Vec<[u8; 4]>>,
    /// Per-point normals (`nx ny nz`), as written (not renormalised).
    pub normals: Option<Vec<[f32; 3]>>,
    /// Triangles (indices into `positions`, checked in range); polygons are fanned. Empty for a
    /// pure point cloud.
    pub faces: Vec<[u32; 3]>,
}

impl PointCloud {
    /// Whether the file described a surface (it has faces).
    pub fn is_mesh(&self) -> bool {
        !self.faces.is_empty()
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Ty {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}
impl Ty {
    fn parse(s: &str) -> Option<Ty> {
        Some(match s {
            "char" | "int8" => Ty::I8,
            "uchar" | "uint8" => Ty::U8,
            "short" | "int16" => Ty::I16,
            "ushort" | "uint16" => Ty::U16,
            "int" | "int32" => Ty::I32,
            "uint" | "uint32" => Ty::U32,
            "float" | "float32" => Ty::F32,
            "double" | "float64" => Ty::F64,
            _ => return None,
        })
    }
    fn size(self) -> usize {
        match self {
            Ty::I8 | Ty::U8 => 1,
            Ty::I16 | Ty::U16 => 2,
            Ty::I32 | Ty::U32 | Ty::F32 => 4,
            Ty::F64 => 8,
        }
    }
}

#[derive(Clone, Debug)]
enum Prop {
    Scalar(Ty, String),
    List(Ty, Ty, String),
}

#[derive(Clone, Debug)]
struct Element {
    name: String,
    count: usize,
    props: Vec<Prop>,
}

#[derive(Clone, Copy, PartialEq)]
enum Format {
    Ascii,
    Le,
    Be,
}

struct Reader<'a> {
    b: &'a [u8],
    o: usize,
    fmt: Format,
    path: &'a Path,
}

impl Reader<'_> {
    fn err(&self, m: String) -> IoError {
        IoError::format(self.path, self.o as u64, m)
    }
    fn token(&mut self) -> Result<&str, IoError> {
        while self.o < self.b.len() && self.b[self.o].is_ascii_whitespace() {
            self.o += 1;
        }
        let s = self.o;
        while self.o < self.b.len() && !self.b[self.o].is_ascii_whitespace() {
            self.o += 1;
        }
        if s == self.o {
            return Err(self.err("unexpected end of file".into()));
        }
        std::str::from_utf8(&self.b[s..self.o]).map_err(|_| IoError::format(self.path, s as u64, "invalid text"))
    }
    fn value(&mut self, t: Ty) -> Result<f64, IoError> {
        if self.fmt == Format::Ascii {
            let start = self.o;
            let path = self.path;
            let tok = self.token()?;
            return tok.parse::<f64>().map_err(|_| IoError::format(path, start as u64, format!("bad number '{tok}'")));
        }
        let n = t.size();
        if self.o + n > self.b.len() {
            return Err(self.err(format!("truncated: {} bytes needed, {} left", n, self.b.len() - self.o)));
        }
        let mut a = [0u8; 8];
        a[..n].copy_from_slice(&self.b[self.o..self.o + n]);
        if self.fmt == Format::Be {
            a[..n].reverse();
        }
        self.o += n;
        Ok(match t {
            Ty::I8 => a[0] as i8 as f64,
            Ty::U8 => a[0] as f64,
            Ty::I16 => i16::from_le_bytes([a[0], a[1]]) as f64,
            Ty::U16 => u16::from_le_bytes([a[0], a[1]]) as f64,
            Ty::I32 => i32::from_le_bytes([a[0], a[1], a[2], a[3]]) as f64,
            Ty::U32 => u32::from_le_bytes([a[0], a[1], a[2], a[3]]) as f64,
            Ty::F32 => f32::from_le_bytes([a[0], a[1], a[2], a[3]]) as f64,
            Ty::F64 => f64::from_le_bytes(a),
        })
    }
}

/// Parses a PLY file held in memory. `path` names the source in errors.
pub fn parse_ply(path: &Path, b: &[u8]) -> Result<PointCloud, IoError> {
    if !b.starts_with(b"ply") {
        return Err(IoError::format(path, 0, "missing 'ply' magic"));
    }
    let end = b
        .windows(10)
        .position(|w| w == b"end_header")
        .ok_or_else(|| IoError::field(path, "end_header", "header never ends"))?;
    let mut body = end + 10;
    while body < b.len() && b[body] != b'\n' {
        body += 1;
    }
    body += 1;
    let text = std::str::from_utf8(&b[..end]).map_err(|e| IoError::format(path, e.valid_up_to() as u64, "header is not text"))?;
    let mut fmt = None;
    let mut elems: Vec<Element> = Vec::new();
    for line in text.lines() {
        let t: Vec<&str> = line.split_whitespace().collect();
        match t.first().copied() {
            Some("format") => {
                fmt = Some(match t.get(1).copied() {
                    Some("ascii") => Format::Ascii,
                    Some("binary_little_endian") => Format::Le,
                    Some("binary_big_endian") => Format::Be,
                    other => return Err(IoError::field(path, "format", format!("unknown {other:?}"))),
                })
            }
            Some("element") => {
                let (Some(name), Some(count)) = (t.get(1), t.get(2).and_then(|c| c.parse().ok())) else {
                    return Err(IoError::field(path, "element", format!("malformed '{line}'")));
                };
                // one vertex element (found by fuzzing: a second one mixed points with and
                // without colours)
                if *name == "vertex" && elems.iter().any(|e| e.name == "vertex") {
                    return Err(IoError::field(path, "element", "'vertex' declared twice"));
                }
                elems.push(Element { name: name.to_string(), count, props: Vec::new() });
            }
            Some("property") => {
                let e = elems.last_mut().ok_or_else(|| IoError::field(path, "property", "before any element"))?;
                let bad = || IoError::field(path, "property", format!("malformed '{line}'"));
                if t.get(1) == Some(&"list") {
                    let ct = t.get(2).and_then(|s| Ty::parse(s)).ok_or_else(bad)?;
                    let it = t.get(3).and_then(|s| Ty::parse(s)).ok_or_else(bad)?;
                    e.props.push(Prop::List(ct, it, t.get(4).unwrap_or(&"").to_string()));
                } else {
                    let ty = t.get(1).and_then(|s| Ty::parse(s)).ok_or_else(bad)?;
                    e.props.push(Prop::Scalar(ty, t.get(2).unwrap_or(&"").to_string()));
                }
            }
            _ => {}
        }
    }
    let fmt = fmt.ok_or_else(|| IoError::field(path, "format", "missing"))?;
    let mut r = Reader { b, o: body.min(b.len()), fmt, path };
    let mut pc = PointCloud::default();
    for e in &elems {
        let is_vertex = e.name == "vertex";
        let find = |n: &str| e.props.iter().position(|p| matches!(p, Prop::Scalar(_, name) if name == n));
        let xyz = [find("x"), find("y"), find("z")];
        let rgb = [find("red"), find("green"), find("blue"), find("alpha")];
        let nrm = [find("nx"), find("ny"), find("nz")];
        let has_nrm = is_vertex && nrm.iter().all(|i| i.is_some());
        // integer colours are 0..255, float colours 0..1
        let rgb_scale: Vec<f64> = rgb
            .iter()
            .map(|i| match i.map(|i| &e.props[i]) {
                Some(Prop::Scalar(Ty::F32 | Ty::F64, _)) => 255.0,
                _ => 1.0,
            })
            .collect();
        let is_face = e.name == "face";
        let face_list = if is_face {
            e.props.iter().position(|p| matches!(p, Prop::List(_, _, n) if n == "vertex_indices" || n == "vertex_index"))
        } else {
            None
        };
        if is_vertex && xyz.iter().any(|i| i.is_none()) {
            return Err(IoError::field(path, "vertex", "needs x, y and z properties"));
        }
        let has_rgb = is_vertex && rgb[..3].iter().all(|i| i.is_some());
        if e.props.is_empty() {
            continue; // rows without properties occupy no bytes
        }
        // Every row takes at least this many bytes, so the count the header declares is
        // checked against the bytes really left before anything is reserved or read.
        let min_row = match fmt {
            Format::Ascii => 2 * e.props.len(),
            _ => e.props.iter().map(|p| match p {
                Prop::Scalar(t, _) => t.size(),
                Prop::List(ct, _, _) => ct.size(),
            }).sum(),
        };
        let left = b.len().saturating_sub(r.o);
        if e.count.checked_mul(min_row).is_none_or(|need| need > left + usize::from(fmt == Format::Ascii)) {
            return Err(r.err(format!(
                "truncated: element '{}' declares {} rows of at least {min_row} bytes, but {left} bytes are left",
                e.name, e.count
            )));
        }
        if is_vertex {
            pc.positions.reserve(e.count);
            if has_rgb {
                pc.colors = Some(Vec::with_capacity(e.count));
            }
            if has_nrm {
                pc.normals = Some(Vec::with_capacity(e.count));
            }
        }
        if face_list.is_some() {
            pc.faces.reserve(e.count);
        }
        let mut vals = vec![0f64; e.props.len()];
        let mut poly: Vec<u32> = Vec::new();
        for _ in 0..e.count {
            for (k, p) in e.props.iter().enumerate() {
                match p {
                    Prop::Scalar(t, _) => vals[k] = r.value(*t)?,
                    Prop::List(ct, it, _) => {
                        let at = r.o;
                        let n = r.value(*ct)?;
                        if !(0.0..=1e7).contains(&n) || n.fract() != 0.0 {
                            return Err(IoError::format(path, at as u64, format!("bad list length {n}")));
                        }
                        if face_list == Some(k) {
                            poly.clear();
                            for _ in 0..n as usize {
                                let at = r.o;
                                let v = r.value(*it)?;
                                if !(0.0..=u32::MAX as f64).contains(&v) || v.fract() != 0.0 {
                                    return Err(IoError::format(path, at as u64, format!("bad vertex index {v}")));
                                }
                                poly.push(v as u32);
                            }
                            // a fan: (0, i, i+1); fewer than 3 corners make no triangle
                            for i in 1..poly.len().saturating_sub(1) {
                                pc.faces.push([poly[0], poly[i], poly[i + 1]]);
                            }
                        } else if fmt != Format::Ascii {
                            let skip = n as usize * it.size();
                            if r.o + skip > b.len() {
                                return Err(r.err("truncated list".into()));
                            }
                            r.o += skip;
                        } else {
                            for _ in 0..n as usize {
                                r.value(*it)?;
                            }
                        }
                    }
                }
            }
            if is_vertex {
                let p = xyz.map(|i| vals[i.unwrap_or(0)] as f32);
                pc.positions.push(p);
                if let Some(c) = pc.colors.as_mut() {
                    let ch = |k: usize| rgb[k].map(|i| vals[i] * rgb_scale[k]).unwrap_or(255.0).clamp(0.0, 255.0).round() as u8;
                    c.push([ch(0), ch(1), ch(2), ch(3)]);
                }
                if let Some(n) = pc.normals.as_mut() {
                    n.push(nrm.map(|i| vals[i.unwrap_or(0)] as f32));
                }
            }
        }
    }
    let n = pc.positions.len();
    if let Some(bad) = pc.faces.iter().flatten().find(|&&i| i as usize >= n) {
        return Err(IoError::field(path, "face", format!("vertex index {bad} out of range ({n} vertices)")));
    }
    Ok(pc)
}

pub fn load_ply(path: &Path) -> Result<PointCloud, IoError> {
    parse_ply(path, &read_file(path)?)
}

/// Voxelizes points at edge length `voxel_size`: returns the map and its world origin. Colour is
/// the first point's colour in each voxel (white without colours). Non-finite points are skipped.
/// `None` for an empty cloud, a non-positive size, or more than 2^24 voxels along an axis.
pub fn points_to_voxels(pc: &PointCloud, voxel_size: f32) -> Option<(BrickMap, [f32; 3])> {
    if !(voxel_size > 0.0) || !voxel_size.is_finite() {
        return None;
    }
    let pts = pc.positions.iter().enumerate().filter(|(_, p)| p.iter().all(|c| c.is_finite()));
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    for (_, p) in pts.clone() {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    if !lo[0].is_finite() {
        return None;
    }
    let dims = [0, 1, 2].map(|k| (((hi[k] - lo[k]) / voxel_size).floor() as u32).saturating_add(1));
    if dims.iter().any(|&d| d > crate::voxel::bricks::MAX_SIDE) {
        return None; // beyond the brick map's address range
    }
    let mut m = BrickMap::new(dims);
    for (i, p) in pts {
        let q = [0, 1, 2].map(|k| (((p[k] - lo[k]) / voxel_size) as u32).min(dims[k] - 1));
        if !crate::voxel::storage::VoxelRead::is_occupied(&m, q) {
            let c = pc.colors.as_ref().and_then(|c| c.get(i)).copied().unwrap_or([255; 4]);
            m.set(q, Voxel::from_rgba(c));
        }
    }
    Some((m, lo))
}

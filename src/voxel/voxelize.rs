//! Exact CPU voxelizer: mesh → sparse bricks.
//!
//! Surface mode marks exactly the voxels whose closed box meets some triangle (the closed-box
//! rule of [`super::tribox`]). Work is split into 64³ regions processed in parallel with rayon;
//! inside a region each triangle descends an implicit octree ([`super::octree::descend`]) so
//! empty octants are skipped (the original engine's method). Node tests are slightly inflated
//! (conservative) so pruning can never drop a voxel that the exact unit-box test accepts; the
//! result is therefore identical to the brute-force reference [`voxelize_brute_force`].
//!
//! Colour: for every (voxel, triangle) hit the closest point of the triangle to the voxel
//! centre is found, its uv interpolated, the base-colour texture sampled (nearest, repeat) and
//! multiplied by the base colour; the voxel gets the mean over its triangles. Normal: mean of the
//! unit face normals (world space).
//!
//! Solid mode additionally fills voxels whose centre is inside the mesh by parity along +x
//! through voxel-centre rows, with a top-left tie rule so shared edges and vertices are counted
//! once. Input with open edges is rejected with [`VoxelizeError::NotWatertight`] unless
//! `allow_open` is set, in which case rows with an odd crossing count are left surface-only
//! (documented fallback).

use rayon::prelude::*;

use super::bricks::{Brick, BrickMap};
use super::input::{InputError, VoxelizeInput};
use super::octree::descend;
use super::storage::{pack_normal, Voxel, VoxelRead, VoxelWrite};
use super::tribox::{closest_point_barycentric, TriBox};

const REGION: u32 = 64;
/// Largest grid side accepted by the voxelizer (sparse storage addresses up to 2^24).
pub const MAX_DIM: u32 = 1 << 16;

/// Grid resolution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Resolution {
    /// Cubic voxels; the longest side of the box gets `N` voxels.
    Cube(u32),
    /// Explicit voxel counts per axis (voxels may be non-cubic).
    Dims([u32; 3]),
}

#[derive(Clone, Debug)]
pub struct VoxelizeOptions {
    pub resolution: Resolution,
    /// World-space box to voxelize; `None` fits the model bounds.
    pub bounds: Option<([f32; 3], [f32; 3])>,
    pub solid: bool,
    /// Solid mode on open meshes: fill only rows with even crossing counts instead of failing.
    pub allow_open: bool,
}

impl Default for VoxelizeOptions {
    fn default() -> Self {
        Self { resolution: Resolution::Cube(64), bounds: None, solid: false, allow_open: false }
    }
}

/// World ↔ grid mapping: `grid = (world - origin) / voxel_size`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridMapping {
    pub origin: [f32; 3],
    pub voxel_size: [f32; 3],
    pub dims: [u32; 3],
}

impl GridMapping {
    /// A cubic grid of `resolution`^3 voxels filling the cube at `min` with side `side`.
    pub fn cube(min: [f32; 3], side: f32, resolution: u32) -> Self {
        let n = resolution.max(1);
        Self { origin: min, voxel_size: [side / n as f32; 3], dims: [n; 3] }
    }

    /// The grid's world box (min corner, max corner).
    pub fn world_box(&self) -> ([f32; 3], [f32; 3]) {
        (self.origin, [0, 1, 2].map(|k| self.origin[k] + self.dims[k] as f32 * self.voxel_size[k]))
    }

    pub fn fit(bounds: ([f32; 3], [f32; 3]), res: Resolution) -> Result<Self, VoxelizeError> {
        let (lo, hi) = bounds;
        let ext = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
        if !ext.iter().all(|e| e.is_finite() && *e >= 0.0) {
            return Err(VoxelizeError::BadBounds { min: lo, max: hi });
        }
        match res {
            Resolution::Cube(n) => {
                if n == 0 {
                    return Err(VoxelizeError::BadResolution([0; 3]));
                }
                let m = ext[0].max(ext[1]).max(ext[2]);
                let s = if m > 0.0 { m / n as f32 } else { 1.0 };
                let dims = ext.map(|e| ((e / s).ceil() as u32).clamp(1, n));
                Ok(Self { origin: lo, voxel_size: [s; 3], dims })
            }
            Resolution::Dims(d) => {
                if d.contains(&0) {
                    return Err(VoxelizeError::BadResolution(d));
                }
                let vs = [0, 1, 2].map(|k| if ext[k] > 0.0 { ext[k] / d[k] as f32 } else { 1.0 });
                Ok(Self { origin: lo, voxel_size: vs, dims: d })
            }
        }
    }
    #[inline]
    pub fn to_grid(&self, p: [f32; 3]) -> [f32; 3] {
        [0, 1, 2].map(|k| (p[k] - self.origin[k]) / self.voxel_size[k])
    }
    pub fn voxel_center_world(&self, v: [u32; 3]) -> [f32; 3] {
        [0, 1, 2].map(|k| self.origin[k] + (v[k] as f32 + 0.5) * self.voxel_size[k])
    }
}

#[derive(Debug, thiserror::Error)]
pub enum VoxelizeError {
    #[error(transparent)]
    Input(#[from] InputError),
    #[error("no finite triangles to voxelize")]
    Empty,
    #[error("invalid bounds {min:?}..{max:?}")]
    BadBounds { min: [f32; 3], max: [f32; 3] },
    #[error("invalid resolution {0:?} (each side must be 1..=65536)")]
    BadResolution([u32; 3]),
    #[error("solid voxelization needs a watertight mesh: {open_edges} open edges (an edge not shared by an even number of triangles), first row with odd crossings: {odd_row:?} (use allow_open for the surface-only fallback)")]
    NotWatertight { open_edges: usize, odd_row: Option<[u32; 2]> },
}

#[derive(Clone, Debug, Default)]
pub struct VoxelizeStats {
    pub triangles: usize,
    pub hits: usize,
    pub surface_voxels: usize,
    pub interior_voxels: usize,
}

pub struct Voxelized {
    pub voxels: BrickMap,
    pub mapping: GridMapping,
    pub stats: VoxelizeStats,
}

/// A triangle in grid space with what colouring needs.
#[derive(Clone, Copy)]
pub struct GridTri {
    pub tb: TriBox,
    pub mesh: u32,
    pub idx: [u32; 3],
    pub normal: [f32; 3],
}

/// Transforms every finite triangle of `inputs` to grid space.
pub fn grid_triangles(inputs: &[VoxelizeInput], map: &GridMapping) -> Vec<GridTri> {
    let mut out = Vec::new();
    for (mi, m) in inputs.iter().enumerate() {
        for t in m.indices.chunks_exact(3) {
            let w = [0, 1, 2].map(|k| m.positions[t[k] as usize]);
            let g = w.map(|p| map.to_grid(p));
            if let Some(tb) = TriBox::new(g[0], g[1], g[2]) {
                let e1 = [w[1][0] - w[0][0], w[1][1] - w[0][1], w[1][2] - w[0][2]];
                let e2 = [w[2][0] - w[0][0], w[2][1] - w[0][1], w[2][2] - w[0][2]];
                let n = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]];
                let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
                let normal = if l > 0.0 && l.is_finite() { n.map(|c| c / l) } else { [0.0; 3] };
                out.push(GridTri { tb, mesh: mi as u32, idx: [t[0], t[1], t[2]], normal });
            }
        }
    }
    out
}

/// Inclusive voxel range touched by the closed bounds of a triangle, clipped to the grid.
fn voxel_range(t: &TriBox, dims: [u32; 3]) -> Option<([u32; 3], [u32; 3])> {
    let mut lo = [0u32; 3];
    let mut hi = [0u32; 3];
    for k in 0..3 {
        let a = t.min[k].ceil() - 1.0;
        let b = t.max[k].floor();
        if b < 0.0 || a > (dims[k] - 1) as f32 {
            return None;
        }
        lo[k] = a.max(0.0) as u32;
        hi[k] = (b as u32).min(dims[k] - 1);
        if lo[k] > hi[k] {
            return None;
        }
    }
    Some((lo, hi))
}

/// Voxelizes `inputs` (see module docs).
pub fn voxelize(inputs: &[VoxelizeInput], opts: &VoxelizeOptions) -> Result<Voxelized, VoxelizeError> {
    voxelize_with_progress(inputs, opts, &|_, _| {})
}

/// [`voxelize`] reporting `(regions done, regions total)` from the worker threads.
pub fn voxelize_with_progress(
    inputs: &[VoxelizeInput],
    opts: &VoxelizeOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Voxelized, VoxelizeError> {
    for (i, m) in inputs.iter().enumerate() {
        m.validate(i)?;
    }
    let bounds = match opts.bounds {
        Some(b) => b,
        None => VoxelizeInput::bounds(inputs).ok_or(VoxelizeError::Empty)?,
    };
    let map = GridMapping::fit(bounds, opts.resolution)?;
    if map.dims.iter().any(|&d| d > MAX_DIM) {
        return Err(VoxelizeError::BadResolution(map.dims));
    }
    let tris = grid_triangles(inputs, &map);
    if tris.is_empty() {
        return Err(VoxelizeError::Empty);
    }
    let dims = map.dims;
    let rd = dims.map(|d| d.div_ceil(REGION));
    let nreg = (rd[0] * rd[1] * rd[2]) as usize;
    let mut bins: Vec<Vec<u32>> = vec![Vec::new(); nreg];
    for (ti, t) in tris.iter().enumerate() {
        if let Some((lo, hi)) = voxel_range(&t.tb, dims) {
            for z in lo[2] / REGION..=hi[2] / REGION {
                for y in lo[1] / REGION..=hi[1] / REGION {
                    for x in lo[0] / REGION..=hi[0] / REGION {
                        bins[(x + rd[0] * (y + rd[1] * z)) as usize].push(ti as u32);
                    }
                }
            }
        }
    }
    let total = bins.iter().filter(|b| !b.is_empty()).count();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let results: Vec<(usize, Vec<([u32; 3], Brick)>)> = bins
        .par_iter()
        .enumerate()
        .filter(|(_, b)| !b.is_empty())
        .map(|(ri, bin)| {
            let r = ri as u32;
            let ro = [r % rd[0] * REGION, r / rd[0] % rd[1] * REGION, r / (rd[0] * rd[1]) * REGION];
            let out = region(inputs, &tris, bin, ro, dims);
            let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            progress(d, total);
            out
        })
        .collect();
    let mut voxels = BrickMap::new(dims);
    let mut stats = VoxelizeStats { triangles: tris.len(), ..Default::default() };
    for (hits, bricks) in results {
        stats.hits += hits;
        for (b, brick) in bricks {
            voxels.insert_brick(b, brick);
        }
    }
    stats.surface_voxels = voxels.count();
    if opts.solid {
        if !opts.allow_open {
            let open = open_edge_count(inputs);
            if open > 0 {
                return Err(VoxelizeError::NotWatertight { open_edges: open, odd_row: None });
            }
        }
        stats.interior_voxels = fill_solid(&tris, &mut voxels, opts.allow_open)?;
    }
    Ok(Voxelized { voxels, mapping: map, stats })
}

/// Voxelizes one region; returns (hit count, bricks).
fn region(
    inputs: &[VoxelizeInput],
    tris: &[GridTri],
    bin: &[u32],
    ro: [u32; 3],
    dims: [u32; 3],
) -> (usize, Vec<([u32; 3], Brick)>) {
    let mut hits: Vec<u64> = Vec::new();
    let rhi = [0, 1, 2].map(|k| (ro[k] + REGION - 1).min(dims[k] - 1));
    for &ti in bin {
        let t = &tris[ti as usize];
        let Some((lo, hi)) = voxel_range(&t.tb, dims) else { continue };
        let lo = [0, 1, 2].map(|k| lo[k].max(ro[k]));
        let hi = [0, 1, 2].map(|k| hi[k].min(rhi[k]));
        if (0..3).any(|k| lo[k] > hi[k]) {
            continue;
        }
        let mut accept = |o: [u32; 3], s: u32| -> bool {
            if s == 1 {
                return t.tb.overlaps_voxel(o);
            }
            let h = s as f32 * 0.5;
            let c = [o[0] as f32 + h, o[1] as f32 + h, o[2] as f32 + h];
            // Conservative inflation: pruning must never reject what the leaf test accepts.
            let hh = h * (1.0 + 1e-4) + 1e-3;
            t.tb.overlaps(c, [hh; 3])
        };
        let mut leaf = |p: [u32; 3]| {
            let l = [p[0] - ro[0], p[1] - ro[1], p[2] - ro[2]];
            let brick = (l[0] >> 3) | ((l[1] >> 3) << 3) | ((l[2] >> 3) << 6);
            let local = (l[0] & 7) | ((l[1] & 7) << 3) | ((l[2] & 7) << 6);
            hits.push((((brick << 9) | local) as u64) << 32 | ti as u64);
        };
        // Smallest aligned power-of-two node inside the region covering lo..=hi.
        let mut size = REGION;
        let mut o = ro;
        while size > 1 {
            let h = size / 2;
            let c = [0, 1, 2].map(|k| (lo[k] - o[k]) >= h);
            let c2 = [0, 1, 2].map(|k| (hi[k] - o[k]) >= h);
            if c != c2 {
                break;
            }
            for k in 0..3 {
                if c[k] {
                    o[k] += h;
                }
            }
            size = h;
        }
        descend(o, size, lo, hi, &mut accept, &mut leaf);
    }
    let nhits = hits.len();
    hits.sort_unstable();
    let mut bricks = Vec::new();
    let mut i = 0;
    while i < hits.len() {
        let brick = (hits[i] >> 41) as u32;
        let mut items: Vec<(usize, Voxel)> = Vec::new();
        while i < hits.len() && (hits[i] >> 41) as u32 == brick {
            let key = (hits[i] >> 32) as u32;
            let mut j = i;
            let mut col = [0f32; 4];
            let mut nrm = [0f32; 3];
            let local = key & 511;
            let bo = [ro[0] + (brick & 7) * 8, ro[1] + ((brick >> 3) & 7) * 8, ro[2] + (brick >> 6) * 8];
            let p = [bo[0] + (local & 7), bo[1] + ((local >> 3) & 7), bo[2] + (local >> 6)];
            let centre = [p[0] as f32 + 0.5, p[1] as f32 + 0.5, p[2] as f32 + 0.5];
            while j < hits.len() && (hits[j] >> 32) as u32 == key {
                let t = &tris[(hits[j] & 0xffff_ffff) as usize];
                let c = tri_color(inputs, t, centre);
                for k in 0..4 {
                    col[k] += c[k];
                }
                for k in 0..3 {
                    nrm[k] += t.normal[k];
                }
                j += 1;
            }
            let n = (j - i) as f32;
            let rgba = col.map(|c| ((c / n).clamp(0.0, 1.0) * 255.0).round() as u8);
            items.push((local as usize, Voxel { rgba, normal: pack_normal(nrm) }));
            i = j;
        }
        let bc = [(ro[0] >> 3) + (brick & 7), (ro[1] >> 3) + ((brick >> 3) & 7), (ro[2] >> 3) + (brick >> 6)];
        bricks.push((bc, Brick::from_sorted(items.into_iter())));
    }
    (nhits, bricks)
}

/// Colour (0..1 RGBA) of triangle `t` at its closest point to `centre` (grid space).
fn tri_color(inputs: &[VoxelizeInput], t: &GridTri, centre: [f32; 3]) -> [f32; 4] {
    let m = &inputs[t.mesh as usize];
    let base = m.base_color;
    let (Some(uvs), Some(tex)) = (&m.uvs, &m.texture) else { return base };
    let v = t.tb.vertices();
    let w = closest_point_barycentric(centre, v[0], v[1], v[2]);
    let uv = [0, 1].map(|k| {
        w[0] * uvs[t.idx[0] as usize][k] + w[1] * uvs[t.idx[1] as usize][k] + w[2] * uvs[t.idx[2] as usize][k]
    });
    let s = tex.sample(uv);
    [0, 1, 2, 3].map(|k| s[k] as f32 / 255.0 * base[k])
}

/// Brute-force reference: every voxel × every triangle with the same SAT test. Returns the
/// sorted linear indices `x + dx (y + dy z)` of the occupied voxels. For tests only (slow).
pub fn voxelize_brute_force(tris: &[GridTri], dims: [u32; 3]) -> Vec<u64> {
    let mut out = Vec::new();
    for z in 0..dims[2] {
        for y in 0..dims[1] {
            for x in 0..dims[0] {
                if tris.iter().any(|t| t.tb.overlaps_voxel([x, y, z])) {
                    out.push(x as u64 + dims[0] as u64 * (y as u64 + dims[1] as u64 * z as u64));
                }
            }
        }
    }
    out
}

/// Canonical 2-D edge function: exactly antisymmetric in the edge direction.
#[inline]
fn edge_fn(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> f64 {
    if (a[0], a[1]) <= (b[0], b[1]) {
        (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
    } else {
        -((a[0] - b[0]) * (p[1] - b[1]) - (a[1] - b[1]) * (p[0] - b[0]))
    }
}

/// Top-left rule for a counter-clockwise edge a→b (antisymmetric under reversal).
#[inline]
fn owns_edge(a: [f64; 2], b: [f64; 2]) -> bool {
    let d = [b[0] - a[0], b[1] - a[1]];
    d[1] < 0.0 || (d[1] == 0.0 && d[0] < 0.0)
}

/// x coordinate where the row through (y, z) = `p` crosses triangle `t`, if it does.
fn row_crossing(t: &TriBox, p: [f64; 2]) -> Option<f64> {
    let v = t.vertices();
    let q = v.map(|w| [w[1] as f64, w[2] as f64]);
    let (a, mut b, mut c) = (0usize, 1usize, 2usize);
    let area = edge_fn(q[a], q[b], q[c]);
    if area == 0.0 {
        return None;
    }
    if area < 0.0 {
        std::mem::swap(&mut b, &mut c);
    }
    let area = area.abs();
    let w = [edge_fn(q[b], q[c], p), edge_fn(q[c], q[a], p), edge_fn(q[a], q[b], p)];
    let edges = [(b, c), (c, a), (a, b)];
    for k in 0..3 {
        if w[k] < 0.0 || (w[k] == 0.0 && !owns_edge(q[edges[k].0], q[edges[k].1])) {
            return None;
        }
    }
    Some((w[0] * v[a][0] as f64 + w[1] * v[b][0] as f64 + w[2] * v[c][0] as f64) / area)
}

/// Parity fill of voxel centres; returns the number of interior voxels added.
fn fill_solid(tris: &[GridTri], voxels: &mut BrickMap, allow_open: bool) -> Result<usize, VoxelizeError> {
    let dims = voxels.dims();
    let mut bins: Vec<Vec<u32>> = vec![Vec::new(); dims[2] as usize];
    for (ti, t) in tris.iter().enumerate() {
        let z0 = (t.tb.min[2] - 0.5).ceil().max(0.0);
        let z1 = (t.tb.max[2] - 0.5).floor().min(dims[2] as f32 - 1.0);
        if z1 < z0 {
            continue;
        }
        for z in z0 as u32..=z1 as u32 {
            bins[z as usize].push(ti as u32);
        }
    }
    let rows: Result<Vec<Vec<(u32, u32, u32, u32)>>, VoxelizeError> = bins
        .par_iter()
        .enumerate()
        .map(|(z, bin)| {
            let mut per_row: Vec<Vec<f64>> = vec![Vec::new(); dims[1] as usize];
            for &ti in bin {
                let t = &tris[ti as usize].tb;
                let y0 = (t.min[1] - 0.5).ceil().max(0.0);
                let y1 = (t.max[1] - 0.5).floor().min(dims[1] as f32 - 1.0);
                if y1 < y0 {
                    continue;
                }
                for y in y0 as u32..=y1 as u32 {
                    if let Some(x) = row_crossing(t, [y as f64 + 0.5, z as f64 + 0.5]) {
                        per_row[y as usize].push(x);
                    }
                }
            }
            let mut spans = Vec::new();
            for (y, xs) in per_row.iter_mut().enumerate() {
                if xs.len() % 2 == 1 {
                    if allow_open {
                        continue;
                    }
                    return Err(VoxelizeError::NotWatertight { open_edges: 0, odd_row: Some([y as u32, z as u32]) });
                }
                xs.sort_by(|a, b| a.total_cmp(b));
                for pair in xs.chunks_exact(2) {
                    // voxel centres x+0.5 in [x_in, x_out]
                    let a = (pair[0] - 0.5).ceil().max(0.0);
                    let b = (pair[1] - 0.5).floor().min(dims[0] as f64 - 1.0);
                    if b >= a {
                        spans.push((a as u32, b as u32, y as u32, z as u32));
                    }
                }
            }
            Ok(spans)
        })
        .collect();
    let mut added = 0;
    for spans in rows? {
        for (a, b, y, z) in spans {
            // interior colour: the last surface voxel met along the row (or the first after it)
            let mut fill = None;
            for x in (0..a).rev() {
                if let Some(v) = voxels.get([x, y, z]) {
                    fill = Some(v);
                    break;
                }
            }
            for x in a..=b {
                match voxels.get([x, y, z]) {
                    Some(v) => fill = Some(v),
                    None => {
                        let v = fill.map(|v| Voxel { rgba: v.rgba, normal: 0 }).unwrap_or(Voxel::from_rgba([255; 4]));
                        voxels.set([x, y, z], v);
                        added += 1;
                    }
                }
            }
        }
    }
    Ok(added)
}

/// Number of undirected edges (vertices welded by exact position) used by an odd number of
/// non-degenerate triangles. Zero for a closed (watertight) mesh.
pub fn open_edge_count(inputs: &[VoxelizeInput]) -> usize {
    use std::collections::HashMap;
    let mut ids: HashMap<[u32; 3], u32> = HashMap::new();
    let mut edges: HashMap<(u32, u32), u32> = HashMap::new();
    for m in inputs {
        for t in m.indices.chunks_exact(3) {
            let v = [0, 1, 2].map(|k| {
                let p = m.positions[t[k] as usize].map(|c| if c == 0.0 { 0 } else { c.to_bits() });
                let n = ids.len() as u32;
                *ids.entry(p).or_insert(n)
            });
            if v[0] == v[1] || v[1] == v[2] || v[2] == v[0] {
                continue;
            }
            for (a, b) in [(v[0], v[1]), (v[1], v[2]), (v[2], v[0])] {
                *edges.entry((a.min(b), a.max(b))).or_insert(0) += 1;
            }
        }
    }
    edges.values().filter(|&&c| c % 2 == 1).count()
}

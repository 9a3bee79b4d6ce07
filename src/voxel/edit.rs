//! Voxel editing on a [`ChunkStore`]: brush shapes ([`BrushShape`]: sphere or box of a size in
//! voxels), the brush settings the viewer's "Voxel edit" tool changes ([`BrushSettings`], with
//! their ranges and labels here rather than in the UI file), the undo / redo history of edits
//! ([`History`]), and picking: the voxel and entry face under a screen position
//! ([`pick_cursor`]: the camera's ray through the cursor, `scene::pick::camera_ray`, then the
//! CPU DDA over the stored chunks, [`pick_ray`]).
#![deny(unsafe_code)]
use std::ops::RangeInclusive;

use glam::{DVec3, Vec2};

use super::chunk_store::{ChunkKey, ChunkStore, VoxelChange};
use super::dda::{raycast, Ray};
use super::storage::{Voxel, VoxelRead};
use crate::scene::{Camera, TerrainSource};

pub use super::chunk_store::Brush;

/// The region a brush covers around its centre.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum BrushShape {
    /// Voxels whose centre lies within `size` of the centre (Euclidean).
    #[default]
    Sphere,
    /// Voxels whose centre lies within `size` of the centre along every axis: around a voxel
    /// centre, a cube of `2 size + 1` voxels.
    Box,
}

impl BrushShape {
    /// Every shape with its UI label.
    pub const ALL: [(BrushShape, &'static str); 2] = [(BrushShape::Sphere, "sphere"), (BrushShape::Box, "box")];

    /// Whether offset `d` (voxel centre minus brush centre, in voxels) lies in the shape of `size`.
    pub fn contains(self, d: [f64; 3], size: f64) -> bool {
        match self {
            BrushShape::Sphere => d[0] * d[0] + d[1] * d[1] + d[2] * d[2] <= size * size,
            BrushShape::Box => d.iter().all(|c| c.abs() <= size),
        }
    }
}

/// What a click does with the brush.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum BrushMode {
    /// Fill with the colour, centred on the empty voxel in front of the picked face.
    #[default]
    Add,
    /// Clear, centred on the picked voxel.
    Remove,
    /// Recolour solid voxels only, centred on the picked voxel.
    Paint,
}

impl BrushMode {
    /// Every mode with its UI label.
    pub const ALL: [(BrushMode, &'static str); 3] = [(BrushMode::Add, "add"), (BrushMode::Remove, "remove"), (BrushMode::Paint, "paint")];
}

/// Brush sizes the tool offers (sphere radius / box half-extent, voxels).
pub const BRUSH_SIZE: RangeInclusive<u32> = 1..=32;
/// UI labels of the brush settings.
pub const MODE_LABEL: &str = "mode";
pub const SHAPE_LABEL: &str = "shape";
pub const SIZE_LABEL: &str = "size (voxels: sphere radius / box half-extent)";
pub const COLOUR_LABEL: &str = "colour (add and paint)";

/// The brush of the "Voxel edit" tool.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct BrushSettings {
    pub mode: BrushMode,
    pub shape: BrushShape,
    /// Radius (sphere) or half-extent (box) in voxels, within [`BRUSH_SIZE`].
    pub size: u32,
    /// sRGB colour of added / painted voxels (always stored opaque).
    pub colour: [u8; 3],
}

impl Default for BrushSettings {
    fn default() -> Self {
        let [r, g, b, _] = super::terrain::STONE;
        Self { mode: BrushMode::Add, shape: BrushShape::Sphere, size: 2, colour: [r, g, b] }
    }
}

impl BrushSettings {
    /// The voxel key of the colour (RGBA8, little-endian, alpha 255: never 0 = air).
    pub fn key(&self) -> u32 {
        let [r, g, b] = self.colour;
        u32::from_le_bytes([r, g, b, 255])
    }
    /// The size clamped into [`BRUSH_SIZE`].
    pub fn size(&self) -> f64 {
        self.size.clamp(*BRUSH_SIZE.start(), *BRUSH_SIZE.end()) as f64
    }
    /// What the brush does to a voxel it covers.
    pub fn brush(&self) -> Brush {
        match self.mode {
            BrushMode::Add => Brush::Add(self.key()),
            BrushMode::Remove => Brush::Remove,
            BrushMode::Paint => Brush::Paint(self.key()),
        }
    }
    /// The brush centre for a pick (world voxel coordinates, the voxel's centre): adding
    /// starts in the empty voxel in front of the picked face, removing and painting at the
    /// picked voxel.
    pub fn centre(&self, pick: &VoxelPick) -> [f64; 3] {
        let v = match self.mode {
            BrushMode::Add => std::array::from_fn(|a| pick.voxel[a] + pick.normal[a] as i64),
            BrushMode::Remove | BrushMode::Paint => pick.voxel,
        };
        v.map(|c| c as f64 + 0.5)
    }
}

/// What the "Voxel edit" tool shows and changes: the brush, the `.vox` path of Save / Load, and
/// (set by the viewer every frame) the undo / redo depths and what can be edited.
#[derive(Clone, Debug, PartialEq)]
pub struct EditorState {
    pub brush: BrushSettings,
    pub path: String,
    /// Edits that can be undone / redone.
    pub edits: usize,
    pub redos: usize,
    /// A description of the editable world (None: nothing to edit, e.g. no meshed terrain).
    pub world: Option<String>,
    /// Where the pointer is over the view (NDC, y down), set by the tool each frame (None: over
    /// a window, or off the view).
    pub hover: Option<[f32; 2]>,
    /// The brush's outline at the voxel under `hover` (`brush_outline`, world segments), set by
    /// the viewer each frame; empty when nothing is under the pointer.
    pub preview: Vec<[DVec3; 2]>,
    /// A stroke is being dragged (the primary button went down on the view and is held).
    pub stroking: bool,
}

impl Default for EditorState {
    fn default() -> Self {
        Self { brush: BrushSettings::default(), path: "voxen-world.vox".into(), edits: 0, redos: 0, world: None, hover: None, preview: Vec::new(), stroking: false }
    }
}

/// Segments of a circle outline.
const CIRCLE_SEGMENTS: usize = 32;

/// The outline of what `b` covers for `pick`, as world-space segments (y up, `voxel_size`
/// metres a voxel): a box brush's 12 edges around the voxels it covers (half-extent `size`
/// voxels about the centre voxel: `size + 0.5` from its centre), a sphere brush's three great
/// circles of radius `size + 0.5` about its centre, the outer hull of its voxels' faces.
pub fn brush_outline(b: &BrushSettings, pick: &VoxelPick, voxel_size: f64) -> Vec<[DVec3; 2]> {
    let c = b.centre(pick);
    let world = |t: DVec3| DVec3::new(t.x, t.z, -t.y) * voxel_size;
    let r = b.size() + 0.5;
    let c = DVec3::from(c);
    match b.shape {
        BrushShape::Box => {
            let mut out = Vec::with_capacity(12);
            let corner = |i: usize| c + DVec3::new(if i & 1 == 0 { -r } else { r }, if i & 2 == 0 { -r } else { r }, if i & 4 == 0 { -r } else { r });
            for i in 0..8usize {
                for bit in [1usize, 2, 4] {
                    if i & bit == 0 {
                        out.push([world(corner(i)), world(corner(i | bit))]);
                    }
                }
            }
            out
        }
        BrushShape::Sphere => {
            let mut out = Vec::with_capacity(3 * CIRCLE_SEGMENTS);
            for (u, v) in [(DVec3::X, DVec3::Y), (DVec3::X, DVec3::Z), (DVec3::Y, DVec3::Z)] {
                let at = |k: usize| {
                    let a = k as f64 / CIRCLE_SEGMENTS as f64 * std::f64::consts::TAU;
                    world(c + (u * a.cos() + v * a.sin()) * r)
                };
                out.extend((0..CIRCLE_SEGMENTS).map(|k| [at(k), at(k + 1)]));
            }
            out
        }
    }
}

/// Most voxel changes the history keeps (32 bytes each: 128 MiB); the oldest edits are
/// forgotten beyond it (a single larger edit is kept alone).
pub const MAX_HISTORY_CHANGES: usize = 1 << 22;

/// Undo and redo stacks of edits (each edit: its voxel changes, before and after).
#[derive(Default, Debug)]
pub struct History {
    undo: Vec<Vec<VoxelChange>>,
    redo: Vec<Vec<VoxelChange>>,
    /// The last undo entry is a dragged stroke that `record_stroke` may still extend.
    open: bool,
}

impl History {
    /// Records an applied edit (nothing when it changed nothing); clears the redo stack.
    pub fn record(&mut self, changes: Vec<VoxelChange>) {
        self.open = false;
        self.push(changes);
    }

    /// Records one application of a dragged stroke: the first (`continued` false) starts a new
    /// undo entry, the next ones join it, so one undo takes back the whole stroke. An undo,
    /// redo or other edit in between closes the stroke (a continued one then starts afresh).
    pub fn record_stroke(&mut self, changes: Vec<VoxelChange>, continued: bool) {
        if continued && self.open && !self.undo.is_empty() {
            if let Some(last) = self.undo.last_mut() {
                last.extend(changes);
            }
            self.redo.clear();
            return;
        }
        let before = self.undo.len();
        self.push(changes);
        self.open = self.undo.len() > before;
    }

    fn push(&mut self, changes: Vec<VoxelChange>) {
        if changes.is_empty() {
            return;
        }
        self.undo.push(changes);
        self.redo.clear();
        let mut total: usize = self.undo.iter().map(Vec::len).sum();
        while total > MAX_HISTORY_CHANGES && self.undo.len() > 1 {
            total -= self.undo.remove(0).len();
        }
    }
    /// Undoes the last edit in `store`: the chunks whose mesh changed, or None without one.
    pub fn undo(&mut self, store: &mut ChunkStore) -> Option<Vec<ChunkKey>> {
        self.open = false;
        let changes = self.undo.pop()?;
        let touched = store.apply(changes.iter().rev().map(|&(p, old, _)| (p, old)));
        self.redo.push(changes);
        Some(touched)
    }
    /// Redoes the last undone edit.
    pub fn redo(&mut self, store: &mut ChunkStore) -> Option<Vec<ChunkKey>> {
        self.open = false;
        let changes = self.redo.pop()?;
        let touched = store.apply(changes.iter().map(|&(p, _, new)| (p, new)));
        self.undo.push(changes);
        Some(touched)
    }
    pub fn edits(&self) -> usize {
        self.undo.len()
    }
    pub fn redos(&self) -> usize {
        self.redo.len()
    }
}

/// A picked voxel: its world voxel position (terrain coordinates, z up) and the outward normal
/// of the face the ray entered it through.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct VoxelPick {
    pub voxel: [i64; 3],
    pub normal: [i32; 3],
}

/// The first solid voxel along the world-space ray `eye + t dir` (y up) within `max_voxels`,
/// over the stored chunks of the window whose lowest chunk is `window` (CPU DDA,
/// `voxel::dda::raycast`, robust on axis-parallel rays).
pub fn pick_ray(store: &ChunkStore, source: &TerrainSource, window: ChunkKey, eye: DVec3, dir: DVec3, max_voxels: f32) -> Option<VoxelPick> {
    let cs = source.chunk_size() as i64;
    let lo = window.map(|c| c as i64 * cs);
    let o = source.terrain_point(eye) - DVec3::new(lo[0] as f64, lo[1] as f64, lo[2] as f64);
    let d = DVec3::new(dir.x, -dir.z, dir.y).normalize_or_zero();
    if d == DVec3::ZERO || !o.is_finite() {
        return None;
    }
    // the window in voxels along terrain x, y (horizontal) and z (up)
    let dims = [source.window[0], source.window[2], source.window[1]].map(|w| w * cs as u32);
    let view = WindowVoxels { store, lo, dims };
    let ray = Ray { origin: [o.x as f32, o.y as f32, o.z as f32], dir: [d.x as f32, d.y as f32, d.z as f32] };
    let hit = raycast(&view, &ray, 0.0, max_voxels)?;
    Some(VoxelPick { voxel: std::array::from_fn(|a| lo[a] + hit.voxel[a] as i64), normal: hit.normal })
}

/// The voxel under screen position `ndc` (Vulkan NDC: x right, y down, -1..1; see
/// `ui::viewport::ndc`) of `camera` at `aspect`: the same ray as mesh picking
/// (`scene::pick::camera_ray`), then [`pick_ray`].
pub fn pick_cursor(camera: &Camera, aspect: f32, ndc: Vec2, store: &ChunkStore, source: &TerrainSource, window: ChunkKey, max_voxels: f32) -> Option<VoxelPick> {
    let (origin, dir) = crate::scene::pick::camera_ray(camera, aspect, ndc)?;
    pick_ray(store, source, window, origin, dir, max_voxels)
}

/// The window's stored voxels as a grid for the DDA (`lo`: its first voxel).
struct WindowVoxels<'a> {
    store: &'a ChunkStore,
    lo: [i64; 3],
    dims: [u32; 3],
}

impl VoxelRead for WindowVoxels<'_> {
    fn dims(&self) -> [u32; 3] {
        self.dims
    }
    fn get(&self, p: [u32; 3]) -> Option<Voxel> {
        let k = self.store.voxel(std::array::from_fn(|a| self.lo[a] + p[a] as i64));
        (k != 0).then(|| Voxel::from_rgba(k.to_le_bytes()))
    }
    fn memory_bytes(&self) -> usize {
        std::mem::size_of::<Self>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::voxel::chunk_store::generate_masked;
    use crate::voxel::mesh::binary::MaskedChunk;
    use crate::voxel::terrain::{TerrainGenerator, TerrainParams};
    use std::collections::{BTreeSet, HashMap};

    const S: u32 = 16;

    /// 3x3x2 generated chunks of 16 (terrain with a surface around z = 10..18).
    fn terrain_store() -> ChunkStore {
        let gen = TerrainGenerator::new(TerrainParams { chunk_size: S, base_height: 14.0, amplitude: 5.0, ..Default::default() });
        let mut st = ChunkStore::new(S).unwrap();
        for z in 0..2 {
            for y in 0..3 {
                for x in 0..3 {
                    st.insert([x, y, z], generate_masked(&gen, [x, y, z]).unwrap());
                }
            }
        }
        st
    }

    /// Every padded voxel of every chunk (ring included), for exact before / after comparisons.
    fn snapshot(st: &ChunkStore) -> HashMap<ChunkKey, Vec<u32>> {
        let n = S + 2;
        st.keys().map(|&k| {
            let c = st.get(k).unwrap();
            let mut v = Vec::with_capacity((n * n * n) as usize);
            for z in 0..n {
                for y in 0..n {
                    for x in 0..n {
                        v.push(c.get([x, y, z]));
                    }
                }
            }
            (k, v)
        })
        .collect()
    }

    /// Every ring voxel equals the loaded neighbour's voxel, and the masks equal the keys.
    fn assert_rings_consistent(st: &ChunkStore) {
        let s = S as i64;
        for &k in st.keys() {
            let c = st.get(k).unwrap();
            assert!(c.masks_match_keys(), "chunk {k:?}: masks");
            let (lo, _) = st.chunk_box(k);
            for z in 0..s + 2 {
                for y in 0..s + 2 {
                    for x in 0..s + 2 {
                        let q = [x, y, z];
                        if q.iter().all(|&v| (1..=s).contains(&v)) {
                            continue;
                        }
                        let p: [i64; 3] = std::array::from_fn(|a| lo[a] + q[a] - 1);
                        let (nk, _) = st.locate(p);
                        if st.get(nk).is_some() {
                            assert_eq!(c.get(q.map(|v| v as u32)), st.voxel(p), "chunk {k:?} ring {q:?}");
                        }
                    }
                }
            }
        }
    }

    /// The chunks an edit must re-mesh: each changed voxel's owner, and every loaded chunk
    /// whose ring holds a voxel whose occupancy changed.
    fn expected_touched(st: &ChunkStore, changes: &[VoxelChange]) -> BTreeSet<ChunkKey> {
        let mut t = BTreeSet::new();
        for &(p, old, new) in changes {
            t.insert(st.locate(p).0);
            if (old == 0) != (new == 0) {
                for &k in st.keys() {
                    let (lo, hi) = st.chunk_box(k);
                    if (0..3).all(|a| p[a] >= lo[a] - 1 && p[a] <= hi[a]) {
                        t.insert(k);
                    }
                }
            }
        }
        t
    }

    #[test]
    fn box_brush_changes_exactly_its_voxels_touches_exactly_the_affected_chunks_and_undoes() {
        for (shape, centre, size, brush) in [
            // a box across the corner of chunks (0..2, 0..2, 0..2): 8 owners and their rings
            (BrushShape::Box, [16.5, 16.5, 15.5], 3.0, Brush::Add(0xFF00_00FF)),
            (BrushShape::Box, [16.5, 16.5, 15.5], 3.0, Brush::Remove),
            // painting across a border re-meshes the owners only (ring colours are not meshed)
            (BrushShape::Box, [16.5, 20.5, 12.5], 4.0, Brush::Paint(0xFF12_3456)),
            // inside one chunk, away from every border: only the owner
            (BrushShape::Box, [24.5, 24.5, 8.5], 2.0, Brush::Add(0xFF00_FF00)),
            (BrushShape::Sphere, [16.0, 16.0, 16.0], 5.0, Brush::Remove),
            // half outside the loaded chunks: the missing part is skipped
            (BrushShape::Box, [1.5, 1.5, 1.5], 4.0, Brush::Add(0xFF00_FF00)),
        ] {
            let mut st = terrain_store();
            let before = snapshot(&st);
            let voxels_before: HashMap<[i64; 3], u32> = (-8..40).flat_map(|z| (-8..56).flat_map(move |y| (-8..56).map(move |x| [x, y, z]))).map(|p| (p, st.voxel(p))).collect();
            let (changes, touched) = st.apply_brush(shape, centre, size, brush);
            let by_voxel: HashMap<[i64; 3], (u32, u32)> = changes.iter().map(|c| (c.0, (c.1, c.2))).collect();
            assert!(!changes.is_empty(), "{shape:?} at {centre:?} changes something");
            // Brute force: every voxel of the region is in the shape or not, and changes exactly
            // as the brush says.
            let mut n_changed = 0;
            for (&p, &old) in &voxels_before {
                let d = [0, 1, 2].map(|a| p[a] as f64 + 0.5 - centre[a]);
                let loaded = st.get(st.locate(p).0).is_some();
                let inside = loaded && match shape {
                    BrushShape::Box => d.iter().all(|c| c.abs() <= size),
                    BrushShape::Sphere => d.iter().map(|c| c * c).sum::<f64>() <= size * size,
                };
                let want = match (inside, brush) {
                    (false, _) => old,
                    (true, Brush::Add(k)) => k,
                    (true, Brush::Remove) => 0,
                    (true, Brush::Paint(k)) => if old != 0 { k } else { 0 },
                };
                assert_eq!(st.voxel(p), want, "{shape:?} {brush:?}: voxel {p:?}");
                n_changed += (want != old) as usize;
                if let Some(&c) = by_voxel.get(&p) {
                    assert_eq!(c, (old, want));
                }
            }
            assert_eq!(changes.len(), n_changed, "one change per changed voxel");
            assert_eq!(by_voxel.len(), changes.len(), "each voxel changes once");
            if let BrushShape::Box = shape {
                let side = 2 * size as usize + 1;
                assert!(changes.len() <= side * side * side);
            }
            // Touched: the owners of changed voxels plus the neighbours whose ring occupancy
            // changed, each once, nothing else.
            let set: BTreeSet<ChunkKey> = touched.iter().copied().collect();
            assert_eq!(set.len(), touched.len(), "each chunk once");
            assert_eq!(set, expected_touched(&st, &changes), "{shape:?} {brush:?} at {centre:?}");
            if matches!(brush, Brush::Paint(_)) {
                let owners: BTreeSet<ChunkKey> = changes.iter().map(|c| st.locate(c.0).0).collect();
                assert_eq!(set, owners);
                assert!(owners.len() > 1, "the paint box crosses a border");
            }
            assert_rings_consistent(&st);
            // Undo restores every padded voxel exactly; redo gives the edit back.
            let after = snapshot(&st);
            let mut h = History::default();
            h.record(changes.clone());
            let undo_touched: BTreeSet<ChunkKey> = h.undo(&mut st).unwrap().into_iter().collect();
            assert_eq!(undo_touched, set, "undo re-meshes the same chunks");
            assert!(snapshot(&st) == before, "undo restores exactly");
            assert!(h.undo(&mut st).is_none() && h.redos() == 1);
            h.redo(&mut st).unwrap();
            assert!(snapshot(&st) == after, "redo restores the edit");
            assert_eq!((h.edits(), h.redos()), (1, 0));
        }
    }

    #[test]
    fn a_box_of_half_extent_h_is_a_cube_of_2h_plus_1_and_size_one_chunks_work() {
        let mut st = ChunkStore::new(S).unwrap();
        for k in [[0, 0, 0], [1, 0, 0]] {
            st.insert(k, MaskedChunk::new([S; 3]).unwrap());
        }
        let (changes, touched) = st.apply_box([10.5, 5.5, 5.5], 3.0, Brush::Add(7));
        assert_eq!(changes.len(), 7 * 7 * 7);
        let xs: BTreeSet<i64> = changes.iter().map(|c| c.0[0]).collect();
        assert_eq!(xs, (7..=13).collect());
        assert_eq!(touched, vec![[0, 0, 0]], "x 7..=13 stays inside chunk 0 (0..16): its ring at x = 16 is untouched");
        let (_, touched) = st.apply_box([14.5, 5.5, 5.5], 1.0, Brush::Add(7));
        assert_eq!(touched.len(), 2, "x 13..=15 reaches chunk 1's ring: {touched:?}");
        // 1-voxel chunks: a voxel is on both borders of its chunk along every axis.
        let mut one = ChunkStore::new(1).unwrap();
        for x in -1..=1 {
            one.insert([x, 0, 0], MaskedChunk::new([1; 3]).unwrap());
        }
        assert_eq!(one.set_voxel([0, 0, 0], 5).len(), 3);
        assert_eq!(one.get([-1, 0, 0]).unwrap().get([2, 1, 1]), 5);
        assert_eq!(one.get([1, 0, 0]).unwrap().get([0, 1, 1]), 5);
    }

    #[test]
    fn insert_synced_copies_edited_neighbours_into_the_ring() {
        let gen = TerrainGenerator::new(TerrainParams { chunk_size: S, base_height: 14.0, amplitude: 5.0, ..Default::default() });
        let mut st = ChunkStore::new(S).unwrap();
        st.insert([0, 0, 0], generate_masked(&gen, [0, 0, 0]).unwrap());
        // edit chunk 0's border while chunk 1 is not loaded
        let (changes, _) = st.apply_box([15.5, 8.5, 5.5], 2.0, Brush::Remove);
        assert!(!changes.is_empty());
        let fresh = generate_masked(&gen, [1, 0, 0]).unwrap();
        assert!(st.insert_synced([1, 0, 0], fresh), "the ring's occupancy changed");
        assert_rings_consistent(&st);
        // a chunk whose neighbours are unedited needs nothing
        assert!(!st.insert_synced([0, 1, 0], generate_masked(&gen, [0, 1, 0]).unwrap()));
    }

    #[test]
    fn history_forgets_the_oldest_edits_beyond_its_budget() {
        let mut h = History::default();
        let big = vec![([0, 0, 0], 0, 1); MAX_HISTORY_CHANGES / 2 + 1];
        h.record(big.clone());
        h.record(big.clone());
        assert_eq!(h.edits(), 1, "two halves exceed the budget: the first is forgotten");
        h.record(Vec::new());
        assert_eq!(h.edits(), 1, "an empty edit is not recorded");
    }

    #[test]
    fn a_dragged_stroke_is_one_undo_entry_and_undo_takes_all_of_it_back() {
        let mut st = terrain_store();
        let before = snapshot(&st);
        let mut h = History::default();
        let mut applied = 0;
        for (i, x) in [8.5, 10.5, 12.5, 14.5, 16.5].into_iter().enumerate() {
            let (changes, _) = st.apply_box([x, 8.5, 12.5], 1.0, Brush::Remove);
            applied += !changes.is_empty() as usize;
            h.record_stroke(changes, i > 0);
        }
        assert!(applied >= 4);
        assert_eq!(h.edits(), 1, "one stroke, one undo entry");
        h.undo(&mut st).unwrap();
        assert!(snapshot(&st) == before, "the undo takes the whole stroke back");
        assert!(h.redo(&mut st).is_some());
        // after an undo or a plain edit the stroke is closed: a continued application starts
        // a new entry instead of joining an older one
        let (c, _) = st.apply_box([20.5, 8.5, 12.5], 1.0, Brush::Add(9));
        h.record(c);
        let (c, _) = st.apply_box([22.5, 8.5, 12.5], 1.0, Brush::Add(9));
        h.record_stroke(c, true);
        assert_eq!(h.edits(), 3);
        // an empty first application does not open the previous entry for the next
        let mut h2 = History::default();
        h2.record(vec![([0, 0, 0], 0, 1)]);
        h2.record_stroke(Vec::new(), false);
        h2.record_stroke(vec![([1, 0, 0], 0, 1)], true);
        assert_eq!(h2.edits(), 2);
    }

    #[test]
    fn the_brush_outline_is_the_covered_voxels_hull_in_world_space() {
        let pick = VoxelPick { voxel: [10, 20, 5], normal: [0, 0, 1] };
        let b = BrushSettings { mode: BrushMode::Remove, shape: BrushShape::Box, size: 2, colour: [0; 3] };
        let segs = brush_outline(&b, &pick, 0.5);
        assert_eq!(segs.len(), 12);
        let (lo, hi) = segs.iter().flatten().fold((DVec3::MAX, DVec3::MIN), |(a, c), p| (a.min(*p), c.max(*p)));
        // voxels x 8..=12, y 18..=22, z 3..=7: world (x, z, -y) * 0.5
        assert_eq!((lo, hi), (DVec3::new(4.0, 1.5, -11.5), DVec3::new(6.5, 4.0, -9.0)));
        for [a, c] in &segs {
            assert_eq!(((*a - *c).abs().cmpgt(DVec3::splat(1e-9))).bitmask().count_ones(), 1, "an edge along one axis");
        }
        // a sphere brush adding: centred in front of the picked face, radius size + 0.5
        let s = BrushSettings { mode: BrushMode::Add, shape: BrushShape::Sphere, size: 3, colour: [0; 3] };
        let centre = DVec3::new(10.5, 6.5, -20.5) * 0.5;
        let segs = brush_outline(&s, &pick, 0.5);
        assert_eq!(segs.len(), 3 * CIRCLE_SEGMENTS);
        for p in segs.iter().flatten() {
            assert!(((*p - centre).length() - 3.5 * 0.5).abs() < 1e-9);
        }
    }

    /// A world of 2x2x2 chunks of 16 at voxel size 1: a floor (z 0..4) and a wall at x = 24
    /// (z 4..32); window starting at chunk (0, 0, 0).
    fn wall_world() -> (ChunkStore, TerrainSource) {
        let source = TerrainSource { params: TerrainParams { chunk_size: S, ..Default::default() }, window: [2, 2, 2], voxel_size: 1.0, ..Default::default() };
        let mut st = ChunkStore::new(S).unwrap();
        for z in 0..2 {
            for y in 0..2 {
                for x in 0..2 {
                    st.insert([x, y, z], MaskedChunk::new([S; 3]).unwrap());
                }
            }
        }
        let mut edits = Vec::new();
        for y in 0..32 {
            for x in 0..32 {
                for z in 0..4 {
                    edits.push(([x, y, z], 1));
                }
            }
            for z in 4..32 {
                edits.push(([24, y, z], 2));
            }
        }
        st.apply(edits);
        (st, source)
    }

    /// Where the ray through `ndc` meets the wall's face x = 24 or the floor's top z = 4
    /// (terrain coordinates), computed from the field of view (independent of the projection
    /// matrix and the DDA).
    fn expected(cam: &Camera, aspect: f32, ndc: Vec2) -> VoxelPick {
        let tan = (60f64.to_radians() * 0.5).tan();
        let d = (cam.forward().as_dvec3() + cam.right().as_dvec3() * (ndc.x as f64 * tan * aspect as f64) - cam.up().as_dvec3() * (ndc.y as f64 * tan)).normalize();
        // terrain = (x, -z, y)
        let (o, t) = (DVec3::new(cam.position.x, -cam.position.z, cam.position.y), DVec3::new(d.x, -d.z, d.y));
        let t_wall = if t.x > 0.0 { (24.0 - o.x) / t.x } else { f64::INFINITY };
        let t_floor = if t.z < 0.0 { (4.0 - o.z) / t.z } else { f64::INFINITY };
        let (tt, normal) = if t_wall < t_floor { (t_wall, [-1, 0, 0]) } else { (t_floor, [0, 0, 1]) };
        let p = o + t * tt;
        let mut v = [p.x.floor() as i64, p.y.floor() as i64, p.z.floor() as i64];
        // the hit voxel is behind the face
        if normal[0] == -1 {
            v[0] = 24;
        } else {
            v[2] = 3;
        }
        VoxelPick { voxel: v, normal }
    }

    #[test]
    fn the_cursor_picks_the_voxel_and_face_under_it_at_the_centre_and_near_the_edges() {
        let (st, src) = wall_world();
        // Eye at terrain (12, 16.3, 10.4) = world (12, 10.4, -16.3), looking along +x and a
        // little down.
        let eye = DVec3::new(12.0, 10.4, -16.3);
        let cam = Camera::look_at("c", eye, eye + DVec3::new(1.0, -0.15, 0.0), 60f32.to_radians());
        let aspect = 16.0 / 9.0;
        let mut faces = BTreeSet::new();
        for ndc in [Vec2::ZERO, Vec2::new(0.93, -0.91), Vec2::new(-0.97, 0.2), Vec2::new(0.4, 0.98), Vec2::new(-0.95, 0.96), Vec2::new(0.97, 0.3)] {
            let want = expected(&cam, aspect, ndc);
            let got = pick_cursor(&cam, aspect, ndc, &st, &src, [0, 0, 0], 256.0).unwrap_or_else(|| panic!("ndc {ndc}: nothing picked, want {want:?}"));
            assert_eq!(got, want, "ndc {ndc}");
            faces.insert(got.normal);
        }
        assert_eq!(faces.len(), 2, "both the wall and the floor were picked: {faces:?}");
        // The centre is the view direction: the wall at the eye's y, 12 voxels * 0.15 lower.
        let c = pick_cursor(&cam, aspect, Vec2::ZERO, &st, &src, [0, 0, 0], 256.0).unwrap();
        assert_eq!(c, VoxelPick { voxel: [24, 16, 8], normal: [-1, 0, 0] });
        // The top of the screen looks over the wall (it ends at z = 32): nothing within the window.
        let up = Camera::look_at("u", eye, eye + DVec3::new(1.0, 1.5, 0.0), 60f32.to_radians());
        assert_eq!(pick_cursor(&up, aspect, Vec2::new(0.0, -0.9), &st, &src, [0, 0, 0], 256.0), None);
        // A brush from the pick: adding starts in front of the face, removing at the voxel.
        let mut b = BrushSettings { mode: BrushMode::Add, ..Default::default() };
        assert_eq!(b.centre(&c), [23.5, c.voxel[1] as f64 + 0.5, c.voxel[2] as f64 + 0.5]);
        b.mode = BrushMode::Remove;
        assert_eq!(b.centre(&c)[0], 24.5);
        assert_eq!(b.brush(), Brush::Remove);
        b.size = 99;
        assert_eq!(b.size(), 32.0, "sizes clamp into BRUSH_SIZE");
    }
}

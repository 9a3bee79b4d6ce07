//! Voxel editing of the meshed terrain: brushes, dragged strokes, `.vox` loads, undo / redo and
//! picking on the stored chunks; the touched chunks (and the coarse LOD chunks above them) go
//! back to the mesh workers.
#![deny(unsafe_code)]
use super::{Key, LodKey, TerrainMesh};
use crate::voxel::chunk_store::{Brush, VoxelChange};
use crate::voxel::edit::{BrushShape, VoxelPick};
use glam::DVec3;

impl TerrainMesh {
    /// A brush of `shape` and `size` voxels at `center` (terrain voxels): only the chunks whose
    /// mesh changes (owners, and neighbours whose ring occupancy changed) are re-meshed, on the
    /// workers, from their stored masks, and replace their quads when done (within the upload
    /// budget). The edit goes on the undo stack (the redo stack is cleared). Returns the
    /// touched chunks.
    pub fn edit(&mut self, shape: BrushShape, center: [f64; 3], size: f64, brush: Brush) -> Vec<Key> {
        let (changes, touched) = self.store.apply_brush(shape, center, size, brush);
        self.history.record(changes);
        self.remesh(&touched);
        touched
    }

    /// One application of a dragged stroke (`edit`, but the applications after the first,
    /// `continued`, join the first's undo entry: one undo takes back the whole stroke). The
    /// chunks the stroke touched so far are `last_edit_touched`.
    pub fn edit_stroke(&mut self, shape: BrushShape, center: [f64; 3], size: f64, brush: Brush, continued: bool) -> Vec<Key> {
        let (changes, touched) = self.store.apply_brush(shape, center, size, brush);
        self.history.record_stroke(changes, continued);
        let before = if continued { std::mem::take(&mut self.last_touched) } else { Vec::new() };
        self.remesh(&touched);
        let mut all = before;
        for k in &touched {
            if !all.contains(k) {
                all.push(*k);
            }
        }
        self.last_touched = all;
        touched
    }

    /// Applies `edits` (world voxel, key) as one undoable edit (a loaded `.vox` world);
    /// returns the voxels changed and the chunks touched.
    pub fn edit_voxels(&mut self, edits: impl IntoIterator<Item = ([i64; 3], u32)>) -> (usize, Vec<Key>) {
        let changes: Vec<VoxelChange> = edits.into_iter().filter_map(|(p, new)| {
            let old = self.store.voxel(p);
            let (k, _) = self.store.locate(p);
            (old != new && self.store.get(k).is_some()).then_some((p, old, new))
        }).collect();
        // a voxel listed twice: the last write wins, undo restores the first old value
        let touched = self.store.apply(changes.iter().map(|&(p, _, new)| (p, new)));
        let n = changes.len();
        self.history.record(changes);
        self.remesh(&touched);
        (n, touched)
    }

    /// Undoes the last edit (false when there is none); the touched chunks re-mesh.
    pub fn undo(&mut self) -> bool {
        let Some(touched) = self.history.undo(&mut self.store) else { return false };
        self.remesh(&touched);
        true
    }

    /// Redoes the last undone edit (false when there is none).
    pub fn redo(&mut self) -> bool {
        let Some(touched) = self.history.redo(&mut self.store) else { return false };
        self.remesh(&touched);
        true
    }

    /// Edits that can be undone and redone.
    pub fn history_depth(&self) -> (usize, usize) {
        (self.history.edits(), self.history.redos())
    }

    /// The first solid voxel along a world-space ray from `eye` over the stored chunks of the
    /// window (`voxel::edit::pick_ray`) and the face it enters through: where a brush acts.
    pub fn pick(&self, eye: DVec3, dir: DVec3, max_voxels: f32) -> Option<VoxelPick> {
        crate::voxel::edit::pick_ray(&self.store, &self.source, self.window(), eye, dir, max_voxels)
    }

    /// The voxel under screen position `ndc` of `camera` at `aspect` (`voxel::edit::pick_cursor`).
    pub fn pick_cursor(&self, camera: &crate::scene::Camera, aspect: f32, ndc: glam::Vec2, max_voxels: f32) -> Option<VoxelPick> {
        crate::voxel::edit::pick_cursor(camera, aspect, ndc, &self.store, &self.source, self.window(), max_voxels)
    }

    /// Chunks kept in the store because an edit touched them (`edited`).
    pub fn edited_chunks(&self) -> usize {
        self.edited.len()
    }

    /// The chunks the last edit, undo, redo or `.vox` load sent to re-mesh.
    pub fn last_edit_touched(&self) -> &[Key] {
        &self.last_touched
    }

    /// Re-meshes `touched` on the workers (copies of their stored masked chunks).
    fn remesh(&mut self, touched: &[Key]) {
        self.last_touched = touched.to_vec();
        self.edited.extend(touched.iter().copied());
        for &k in touched {
            if let Some(c) = self.store.get(k).cloned() {
                if self.send((0, k), Some(c)) {
                    self.stats.remesh_requests += 1;
                }
            }
        }
        // The coarse chunks above them, generated again with the edits.
        let mut above: Vec<LodKey> = Vec::new();
        for l in 1..self.rings.levels() as u8 {
            for &k in touched {
                let a = (l, k.map(|v| v.div_euclid(1 << l)));
                if self.rings.contains(a) && !above.contains(&a) {
                    above.push(a);
                }
            }
        }
        for a in above {
            if self.send(a, None) {
                self.stats.coarse_remesh_requests += 1;
            }
        }
    }
}

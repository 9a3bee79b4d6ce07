//! How a time-sliced rebuild of the static shadow map splits the meshed terrain
//! (`shadow_rebuild`): the quads each chunk slot draws into the map, by the CPU twin of the
//! shadow cull, cut into contiguous slot ranges of about a budget of quads.
#![deny(unsafe_code)]
use super::TerrainMesh;
use crate::render::passes::terrain_cull::{cull_chunk, shadow_cull_push};
use crate::render::shadow_rebuild::split_slots;
use glam::{DVec3, Mat4};

impl TerrainMesh {
    /// The quads each slot draws into a shadow map of `cells` around world point `origin`
    /// (the drawn chunks, the shadow cull's chunk and face tests).
    pub fn shadow_weights(&self, cells: &[Mat4], origin: DVec3) -> Vec<u64> {
        let slots = self.slots();
        let push = shadow_cull_push(cells, self.source.terrain_point(origin), self.source.voxel_size, self.source.chunk_size(), slots);
        let mut weights = vec![0u64; slots as usize];
        for k in &self.drawn {
            let Some(r) = self.resident.get(k).filter(|r| r.len > 0) else { continue };
            let slot = self.rings.slot(*k);
            let mut e = r.entry;
            e.min[3] = 1;
            let (cmds, _) = cull_chunk(&push, slot, &e);
            weights[slot as usize] = cmds.iter().filter(|c| c[1] == 1).map(|c| c[0] as u64 / 6).sum();
        }
        weights
    }

    /// Contiguous slot ranges of about `budget` shadow quads each, covering every slot.
    pub fn shadow_slices(&self, cells: &[Mat4], origin: DVec3, budget: u64) -> Vec<std::ops::Range<u32>> {
        split_slots(&self.shadow_weights(cells, origin), budget)
    }
}

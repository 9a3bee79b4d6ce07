//! Octrees for empty-space skipping, as in the original engine: empty nodes are never
//! subdivided.
//!
//! * [`descend`] is the implicit octree used by the voxelizer: starting from an aligned cube it
//!   only subdivides nodes that a predicate accepts (the triangle touches the node), so the cost
//!   per triangle is ~ (voxels hit) × log(size) instead of the volume of its bounding box.
//! * [`Octree`] is an explicit occupancy octree built from any voxel storage.

use super::storage::VoxelRead;

/// Visits the leaves (unit cells) of the aligned cube `origin .. origin+size` (size a power of
/// two) that lie inside the inclusive cell range `lo..=hi`, subdividing only nodes for which
/// `accept(origin, size)` is true. `leaf(cell)` is called for each accepted unit cell.
pub fn descend(
    origin: [u32; 3],
    size: u32,
    lo: [u32; 3],
    hi: [u32; 3],
    accept: &mut impl FnMut([u32; 3], u32) -> bool,
    leaf: &mut impl FnMut([u32; 3]),
) {
    for k in 0..3 {
        if origin[k] > hi[k] || origin[k] + size <= lo[k] {
            return;
        }
    }
    if !accept(origin, size) {
        return;
    }
    if size == 1 {
        leaf(origin);
        return;
    }
    let h = size / 2;
    for c in 0..8u32 {
        let o = [origin[0] + (c & 1) * h, origin[1] + ((c >> 1) & 1) * h, origin[2] + ((c >> 2) & 1) * h];
        descend(o, h, lo, hi, accept, leaf);
    }
}

const EMPTY: u32 = u32::MAX;
const FULL_LEAF: u32 = u32::MAX - 1;

/// Explicit occupancy octree: node `i` holds 8 child slots; a slot is `EMPTY`, a leaf marker
/// (an occupied cell of `leaf_size`³ voxels) or the index of a child node.
#[derive(Clone, Debug)]
pub struct Octree {
    pub size: u32,
    pub leaf_size: u32,
    nodes: Vec<[u32; 8]>,
    root_empty: bool,
}

impl Octree {
    /// Builds an octree over `src` whose leaves are `leaf_size`³ cells (power of two ≥ 1).
    pub fn build(src: &dyn VoxelRead, leaf_size: u32) -> Self {
        let d = src.dims();
        let leaf_size = leaf_size.max(1).next_power_of_two();
        let size = d[0].max(d[1]).max(d[2]).max(1).next_power_of_two().max(leaf_size);
        let mut t = Octree { size, leaf_size, nodes: vec![[EMPTY; 8]], root_empty: true };
        src.for_each_occupied(&mut |p, _| t.insert(p));
        t
    }
    fn insert(&mut self, p: [u32; 3]) {
        self.root_empty = false;
        if self.size == self.leaf_size {
            return;
        }
        let mut node = 0usize;
        let mut half = self.size / 2;
        let mut o = [0u32; 3];
        loop {
            let c = descend_child(p, &mut o, half);
            if half == self.leaf_size {
                self.nodes[node][c] = FULL_LEAF;
                return;
            }
            let next = self.nodes[node][c];
            node = if next == EMPTY {
                self.nodes.push([EMPTY; 8]);
                let n = (self.nodes.len() - 1) as u32;
                self.nodes[node][c] = n;
                n as usize
            } else {
                next as usize
            };
            half /= 2;
        }
    }
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }
    /// Size of the largest empty aligned node containing voxel `p`, or 0 if `p` lies in an
    /// occupied leaf. Used to jump over empty space.
    pub fn empty_extent(&self, p: [u32; 3]) -> u32 {
        if p.iter().any(|&c| c >= self.size) {
            return self.size;
        }
        if self.root_empty {
            return self.size;
        }
        if self.size == self.leaf_size {
            return 0;
        }
        let mut node = 0usize;
        let mut half = self.size / 2;
        let mut o = [0u32; 3];
        loop {
            let c = descend_child(p, &mut o, half);
            match self.nodes[node][c] {
                EMPTY => return half,
                FULL_LEAF => return 0,
                n => node = n as usize,
            }
            half /= 2;
        }
    }
    pub fn memory_bytes(&self) -> usize {
        self.nodes.capacity() * 32
    }
}

/// Index (0..8, x in bit 0, y in bit 1, z in bit 2) of the child of the node at `o` with half
/// size `half` that contains `p`; moves `o` to that child's origin.
fn descend_child(p: [u32; 3], o: &mut [u32; 3], half: u32) -> usize {
    let mut c = 0;
    for k in 0..3 {
        if p[k] >= o[k] + half {
            o[k] += half;
            c |= 1 << k;
        }
    }
    c
}

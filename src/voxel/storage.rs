//! Common voxel payload types and the storage trait shared by the dense grid
//! ([`super::grid::DenseGrid`]) and the sparse brick map ([`super::bricks::BrickMap`]).

use bytemuck::{Pod, Zeroable};

/// Per-voxel payload: RGBA8 colour and an octahedral-packed unit normal.
/// Occupancy is stored separately by each storage (a voxel that exists is occupied).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Pod, Zeroable)]
pub struct Voxel {
    /// Straight (not premultiplied) sRGB colour.
    pub rgba: [u8; 4],
    /// Octahedral encoding of the unit normal, 16 bits per component (see [`pack_normal`]).
    pub normal: u32,
}

impl Voxel {
    pub fn new(rgba: [u8; 4], normal: [f32; 3]) -> Self {
        Self { rgba, normal: pack_normal(normal) }
    }
    pub fn from_rgba(rgba: [u8; 4]) -> Self {
        Self { rgba, normal: 0 }
    }
    pub fn normal_f32(&self) -> [f32; 3] {
        unpack_normal(self.normal)
    }
}

/// Octahedral normal encoding (Meyer et al. 2010), 16-bit unorm per component.
/// A zero vector encodes to 0 (decodes to a valid, arbitrary unit vector).
pub fn pack_normal(n: [f32; 3]) -> u32 {
    let l1 = n[0].abs() + n[1].abs() + n[2].abs();
    if !(l1 > 0.0) || !l1.is_finite() {
        return 0;
    }
    let (mut x, mut y) = (n[0] / l1, n[1] / l1);
    if n[2] < 0.0 {
        let (ox, oy) = (x, y);
        x = (1.0 - oy.abs()) * if ox >= 0.0 { 1.0 } else { -1.0 };
        y = (1.0 - ox.abs()) * if oy >= 0.0 { 1.0 } else { -1.0 };
    }
    let q = |v: f32| ((v.clamp(-1.0, 1.0) * 0.5 + 0.5) * 65535.0).round() as u32;
    q(x) | (q(y) << 16)
}

/// Inverse of [`pack_normal`]; always returns a unit vector.
pub fn unpack_normal(p: u32) -> [f32; 3] {
    let x = (p & 0xffff) as f32 / 65535.0 * 2.0 - 1.0;
    let y = (p >> 16) as f32 / 65535.0 * 2.0 - 1.0;
    let z = 1.0 - x.abs() - y.abs();
    let t = (-z).max(0.0);
    let nx = x + if x >= 0.0 { -t } else { t };
    let ny = y + if y >= 0.0 { -t } else { t };
    let len = (nx * nx + ny * ny + z * z).sqrt();
    if len > 0.0 {
        [nx / len, ny / len, z / len]
    } else {
        [0.0, 0.0, 1.0]
    }
}

/// Read access to a bounded voxel volume with dimensions `dims()`; voxel `p` covers the
/// closed box `[p, p+1]` in grid coordinates.
pub trait VoxelRead: Sync {
    fn dims(&self) -> [u32; 3];
    fn get(&self, p: [u32; 3]) -> Option<Voxel>;
    fn is_occupied(&self, p: [u32; 3]) -> bool {
        self.get(p).is_some()
    }
    /// Occupancy with signed coordinates: anything outside the grid is empty.
    fn occupied_i(&self, p: [i32; 3]) -> bool {
        let d = self.dims();
        if p[0] < 0 || p[1] < 0 || p[2] < 0 {
            return false;
        }
        let q = [p[0] as u32, p[1] as u32, p[2] as u32];
        if q[0] >= d[0] || q[1] >= d[1] || q[2] >= d[2] {
            return false;
        }
        self.is_occupied(q)
    }
    /// Calls `f` for every occupied voxel (order is storage specific; by default a dense
    /// x-fastest scan of `get`, for views without a sparse layout of their own).
    fn for_each_occupied(&self, f: &mut dyn FnMut([u32; 3], Voxel)) {
        let d = self.dims();
        for z in 0..d[2] {
            for y in 0..d[1] {
                for x in 0..d[0] {
                    if let Some(v) = self.get([x, y, z]) {
                        f([x, y, z], v);
                    }
                }
            }
        }
    }
    /// Number of occupied voxels.
    fn count(&self) -> usize {
        let mut n = 0;
        self.for_each_occupied(&mut |_, _| n += 1);
        n
    }
    /// Heap + inline bytes used by the storage.
    fn memory_bytes(&self) -> usize;
    /// Inclusive-exclusive bounds `(min, max)` of the occupied voxels, `None` if empty.
    fn occupied_bounds(&self) -> Option<([u32; 3], [u32; 3])> {
        let mut lo = [u32::MAX; 3];
        let mut hi = [0u32; 3];
        let mut any = false;
        self.for_each_occupied(&mut |p, _| {
            any = true;
            for a in 0..3 {
                lo[a] = lo[a].min(p[a]);
                hi[a] = hi[a].max(p[a] + 1);
            }
        });
        any.then_some((lo, hi))
    }
    /// Sorted list of occupied voxels (for comparisons in tests and exporters).
    fn sorted_voxels(&self) -> Vec<([u32; 3], Voxel)> {
        let mut v = Vec::with_capacity(self.count());
        self.for_each_occupied(&mut |p, vx| v.push((p, vx)));
        v.sort_unstable_by_key(|(p, _)| (p[2], p[1], p[0]));
        v
    }
}

/// Write access. Writes outside `dims()` are ignored and return `false`.
pub trait VoxelWrite: VoxelRead {
    fn set(&mut self, p: [u32; 3], v: Voxel) -> bool;
    fn clear(&mut self, p: [u32; 3]) -> bool;
}

/// Writes every occupied voxel of `src` into `dst` (same coordinates).
pub fn copy_occupied(src: &dyn VoxelRead, dst: &mut dyn VoxelWrite) {
    src.for_each_occupied(&mut |p, v| {
        dst.set(p, v);
    });
}

#[inline]
pub(crate) fn in_bounds(p: [u32; 3], d: [u32; 3]) -> bool {
    p[0] < d[0] && p[1] < d[1] && p[2] < d[2]
}

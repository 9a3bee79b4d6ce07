//! Sparse voxel storage: 8³ bricks in a hash map keyed by brick coordinate.
//!
//! Each brick stores a 512-bit occupancy mask and a *compact* payload array holding only the
//! occupied voxels, ordered by local index (rank = popcount of the mask below the voxel).
//! Memory therefore grows with the number of occupied voxels and bricks, never with the
//! grid volume.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

use super::storage::{in_bounds, Voxel, VoxelRead, VoxelWrite};

pub const BRICK: u32 = 8;
pub const BRICK_SHIFT: u32 = 3;
pub const BRICK_VOXELS: usize = 512;

/// Multiplicative hasher for packed brick keys (keys are already well distributed integers).
#[derive(Default, Clone, Copy)]
pub struct BrickKeyHasher(u64);
impl Hasher for BrickKeyHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0.rotate_left(8) ^ b as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        }
    }
    fn write_u64(&mut self, k: u64) {
        self.0 = (k ^ (k >> 29)).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        self.0 ^= self.0 >> 32;
    }
}
pub type BrickHashMap<V> = HashMap<u64, V, BuildHasherDefault<BrickKeyHasher>>;

/// One 8³ brick.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Brick {
    /// Occupancy, bit `i` of word `i / 64` for local index `i = x + 8 y + 64 z`.
    pub occ: [u64; 8],
    /// Payload of occupied voxels in local-index order.
    pub data: Vec<Voxel>,
}

impl Brick {
    #[inline]
    pub fn local_index(l: [u32; 3]) -> usize {
        (l[0] | (l[1] << 3) | (l[2] << 6)) as usize
    }
    #[inline]
    fn rank(&self, i: usize) -> usize {
        let w = i >> 6;
        let mut r = 0;
        for k in 0..w {
            r += self.occ[k].count_ones() as usize;
        }
        r + (self.occ[w] & ((1u64 << (i & 63)) - 1)).count_ones() as usize
    }
    #[inline]
    pub fn occupied(&self, i: usize) -> bool {
        self.occ[i >> 6] >> (i & 63) & 1 == 1
    }
    pub fn get(&self, i: usize) -> Option<Voxel> {
        self.occupied(i).then(|| self.data[self.rank(i)])
    }
    pub fn set(&mut self, i: usize, v: Voxel) -> bool {
        let r = self.rank(i);
        if self.occupied(i) {
            self.data[r] = v;
            false
        } else {
            self.occ[i >> 6] |= 1u64 << (i & 63);
            self.data.insert(r, v);
            true
        }
    }
    pub fn clear(&mut self, i: usize) -> bool {
        if !self.occupied(i) {
            return false;
        }
        let r = self.rank(i);
        self.occ[i >> 6] &= !(1u64 << (i & 63));
        self.data.remove(r);
        true
    }
    pub fn count(&self) -> usize {
        self.data.len()
    }
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }
    /// Builds a brick from `(local index, voxel)` pairs sorted by local index, unique.
    pub fn from_sorted(items: impl Iterator<Item = (usize, Voxel)>) -> Self {
        let mut b = Brick::default();
        for (i, v) in items {
            b.occ[i >> 6] |= 1u64 << (i & 63);
            b.data.push(v);
        }
        b.data.shrink_to_fit();
        b
    }
}

/// Sparse brick map with fixed grid dimensions (each side at most 2^24 voxels: brick
/// coordinates are packed into 21 bits per axis).
#[derive(Clone, Debug, Default)]
pub struct BrickMap {
    dims: [u32; 3],
    bricks: BrickHashMap<Brick>,
    count: usize,
}

#[inline]
pub fn brick_key(b: [u32; 3]) -> u64 {
    b[0] as u64 | ((b[1] as u64) << 21) | ((b[2] as u64) << 42)
}
#[inline]
pub fn brick_coord(k: u64) -> [u32; 3] {
    [(k & 0x1f_ffff) as u32, ((k >> 21) & 0x1f_ffff) as u32, ((k >> 42) & 0x1f_ffff) as u32]
}

/// Largest side of a [`BrickMap`] (brick coordinates are packed into 21 bits per axis).
pub const MAX_SIDE: u32 = 1 << 24;

impl BrickMap {
    pub fn new(dims: [u32; 3]) -> Self {
        Self { dims, bricks: BrickHashMap::default(), count: 0 }
    }
    /// [`BrickMap::new`], or a message naming the size when a side exceeds [`MAX_SIDE`].
    pub fn try_new(dims: [u32; 3]) -> Result<Self, String> {
        if dims.iter().any(|&d| d > MAX_SIDE) {
            return Err(format!("{}x{}x{} voxels: a side exceeds the brick map's maximum of {MAX_SIDE}", dims[0], dims[1], dims[2]));
        }
        Ok(Self::new(dims))
    }
    /// Brick-grid dimensions (number of bricks per axis, rounded up).
    pub fn brick_dims(&self) -> [u32; 3] {
        [self.dims[0].div_ceil(BRICK), self.dims[1].div_ceil(BRICK), self.dims[2].div_ceil(BRICK)]
    }
    pub fn brick_count(&self) -> usize {
        self.bricks.len()
    }
    pub fn brick(&self, b: [u32; 3]) -> Option<&Brick> {
        self.bricks.get(&brick_key(b))
    }
    pub fn brick_occupied(&self, b: [u32; 3]) -> bool {
        self.bricks.contains_key(&brick_key(b))
    }
    pub fn bricks(&self) -> impl Iterator<Item = ([u32; 3], &Brick)> {
        self.bricks.iter().map(|(k, b)| (brick_coord(*k), b))
    }
    /// Inserts a whole brick (replacing any existing one). Empty bricks are dropped.
    pub fn insert_brick(&mut self, b: [u32; 3], brick: Brick) {
        let k = brick_key(b);
        let add = brick.count();
        if let Some(old) = self.bricks.remove(&k) {
            self.count -= old.count();
        }
        if add > 0 {
            self.count += add;
            self.bricks.insert(k, brick);
        }
    }
    /// Bytes per occupied voxel (0 when empty).
    pub fn bytes_per_voxel(&self) -> f64 {
        if self.count == 0 {
            0.0
        } else {
            self.memory_bytes() as f64 / self.count as f64
        }
    }
    pub fn from_read(src: &dyn VoxelRead) -> Self {
        let mut m = Self::new(src.dims());
        super::storage::copy_occupied(src, &mut m);
        m
    }
}

impl VoxelRead for BrickMap {
    fn dims(&self) -> [u32; 3] {
        self.dims
    }
    #[inline]
    fn get(&self, p: [u32; 3]) -> Option<Voxel> {
        if !in_bounds(p, self.dims) {
            return None;
        }
        let b = self.bricks.get(&brick_key([p[0] >> 3, p[1] >> 3, p[2] >> 3]))?;
        b.get(Brick::local_index([p[0] & 7, p[1] & 7, p[2] & 7]))
    }
    #[inline]
    fn is_occupied(&self, p: [u32; 3]) -> bool {
        if !in_bounds(p, self.dims) {
            return false;
        }
        match self.bricks.get(&brick_key([p[0] >> 3, p[1] >> 3, p[2] >> 3])) {
            Some(b) => b.occupied(Brick::local_index([p[0] & 7, p[1] & 7, p[2] & 7])),
            None => false,
        }
    }
    fn for_each_occupied(&self, f: &mut dyn FnMut([u32; 3], Voxel)) {
        for (k, b) in &self.bricks {
            let o = brick_coord(*k);
            let mut r = 0;
            for (w, &bits) in b.occ.iter().enumerate() {
                let mut m = bits;
                while m != 0 {
                    let i = w * 64 + m.trailing_zeros() as usize;
                    m &= m - 1;
                    let p = [o[0] * 8 + (i & 7) as u32, o[1] * 8 + ((i >> 3) & 7) as u32, o[2] * 8 + (i >> 6) as u32];
                    f(p, b.data[r]);
                    r += 1;
                }
            }
        }
    }
    fn count(&self) -> usize {
        self.count
    }
    fn memory_bytes(&self) -> usize {
        // Hash table: key + value per bucket plus one control byte; brick payload on the heap.
        let table = self.bricks.capacity() * (8 + std::mem::size_of::<Brick>() + 1);
        let payload: usize = self.bricks.values().map(|b| b.data.capacity() * std::mem::size_of::<Voxel>()).sum();
        std::mem::size_of::<Self>() + table + payload
    }
}

impl VoxelWrite for BrickMap {
    fn set(&mut self, p: [u32; 3], v: Voxel) -> bool {
        if !in_bounds(p, self.dims) {
            return false;
        }
        let b = self.bricks.entry(brick_key([p[0] >> 3, p[1] >> 3, p[2] >> 3])).or_default();
        if b.set(Brick::local_index([p[0] & 7, p[1] & 7, p[2] & 7]), v) {
            self.count += 1;
        }
        true
    }
    fn clear(&mut self, p: [u32; 3]) -> bool {
        if !in_bounds(p, self.dims) {
            return false;
        }
        let k = brick_key([p[0] >> 3, p[1] >> 3, p[2] >> 3]);
        if let Some(b) = self.bricks.get_mut(&k) {
            if b.clear(Brick::local_index([p[0] & 7, p[1] & 7, p[2] & 7])) {
                self.count -= 1;
            }
            if b.is_empty() {
                self.bricks.remove(&k);
            }
        }
        true
    }
}

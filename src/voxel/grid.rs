//! Dense voxel grid (occupancy bitset + payload array) and a dense scalar density grid.

use super::storage::{in_bounds, Voxel, VoxelRead, VoxelWrite};

/// Dense grid of [`Voxel`]s, x fastest, then y, then z.
#[derive(Clone, Debug)]
pub struct DenseGrid {
    dims: [u32; 3],
    occ: Vec<u64>,
    data: Vec<Voxel>,
    count: usize,
}

impl DenseGrid {
    pub fn new(dims: [u32; 3]) -> Self {
        let n = dims[0] as usize * dims[1] as usize * dims[2] as usize;
        Self { dims, occ: vec![0; n.div_ceil(64)], data: vec![Voxel::default(); n], count: 0 }
    }
    #[inline]
    pub fn index(&self, p: [u32; 3]) -> usize {
        p[0] as usize + self.dims[0] as usize * (p[1] as usize + self.dims[1] as usize * p[2] as usize)
    }
    /// Copies any voxel source into a dense grid.
    pub fn from_read(src: &dyn VoxelRead) -> Self {
        let mut g = Self::new(src.dims());
        super::storage::copy_occupied(src, &mut g);
        g
    }
}

impl VoxelRead for DenseGrid {
    fn dims(&self) -> [u32; 3] {
        self.dims
    }
    #[inline]
    fn get(&self, p: [u32; 3]) -> Option<Voxel> {
        if !in_bounds(p, self.dims) {
            return None;
        }
        let i = self.index(p);
        (self.occ[i >> 6] >> (i & 63) & 1 == 1).then(|| self.data[i])
    }
    #[inline]
    fn is_occupied(&self, p: [u32; 3]) -> bool {
        if !in_bounds(p, self.dims) {
            return false;
        }
        let i = self.index(p);
        self.occ[i >> 6] >> (i & 63) & 1 == 1
    }
    fn for_each_occupied(&self, f: &mut dyn FnMut([u32; 3], Voxel)) {
        let (dx, dy) = (self.dims[0] as usize, self.dims[1] as usize);
        for (w, &bits) in self.occ.iter().enumerate() {
            let mut b = bits;
            while b != 0 {
                let i = w * 64 + b.trailing_zeros() as usize;
                b &= b - 1;
                let p = [(i % dx) as u32, ((i / dx) % dy) as u32, (i / (dx * dy)) as u32];
                f(p, self.data[i]);
            }
        }
    }
    fn count(&self) -> usize {
        self.count
    }
    fn memory_bytes(&self) -> usize {
        std::mem::size_of::<Self>() + self.occ.capacity() * 8 + self.data.capacity() * std::mem::size_of::<Voxel>()
    }
}

impl VoxelWrite for DenseGrid {
    fn set(&mut self, p: [u32; 3], v: Voxel) -> bool {
        if !in_bounds(p, self.dims) {
            return false;
        }
        let i = self.index(p);
        let m = 1u64 << (i & 63);
        if self.occ[i >> 6] & m == 0 {
            self.count += 1;
            self.occ[i >> 6] |= m;
        }
        self.data[i] = v;
        true
    }
    fn clear(&mut self, p: [u32; 3]) -> bool {
        if !in_bounds(p, self.dims) {
            return false;
        }
        let i = self.index(p);
        let m = 1u64 << (i & 63);
        if self.occ[i >> 6] & m != 0 {
            self.count -= 1;
            self.occ[i >> 6] &= !m;
        }
        true
    }
}

/// Dense scalar field (density, CT value, or signed distance), x fastest.
#[derive(Clone, Debug, PartialEq)]
pub struct DensityGrid {
    pub dims: [u32; 3],
    pub data: Vec<f32>,
}

impl DensityGrid {
    pub fn new(dims: [u32; 3], value: f32) -> Self {
        let n = dims[0] as usize * dims[1] as usize * dims[2] as usize;
        Self { dims, data: vec![value; n] }
    }
    pub fn from_fn(dims: [u32; 3], mut f: impl FnMut([u32; 3]) -> f32) -> Self {
        let mut data = Vec::with_capacity(dims[0] as usize * dims[1] as usize * dims[2] as usize);
        for z in 0..dims[2] {
            for y in 0..dims[1] {
                for x in 0..dims[0] {
                    data.push(f([x, y, z]));
                }
            }
        }
        Self { dims, data }
    }
    #[inline]
    pub fn index(&self, p: [u32; 3]) -> usize {
        p[0] as usize + self.dims[0] as usize * (p[1] as usize + self.dims[1] as usize * p[2] as usize)
    }
    pub fn get(&self, p: [u32; 3]) -> Option<f32> {
        in_bounds(p, self.dims).then(|| self.data[self.index(p)])
    }
    pub fn set(&mut self, p: [u32; 3], v: f32) {
        if in_bounds(p, self.dims) {
            let i = self.index(p);
            self.data[i] = v;
        }
    }
    /// (min, max) of the finite values; `None` if there are none.
    pub fn range(&self) -> Option<(f32, f32)> {
        let mut it = self.data.iter().copied().filter(|v| v.is_finite());
        let first = it.next()?;
        Some(it.fold((first, first), |(a, b), v| (a.min(v), b.max(v))))
    }
    pub fn memory_bytes(&self) -> usize {
        std::mem::size_of::<Self>() + self.data.capacity() * 4
    }
    /// Voxels with value `>= threshold` as an occupancy grid (grey colour = normalised value).
    pub fn threshold(&self, threshold: f32) -> DenseGrid {
        let (lo, hi) = self.range().unwrap_or((0.0, 1.0));
        let span = if hi > lo { hi - lo } else { 1.0 };
        let mut g = DenseGrid::new(self.dims);
        for z in 0..self.dims[2] {
            for y in 0..self.dims[1] {
                for x in 0..self.dims[0] {
                    let v = self.data[self.index([x, y, z])];
                    if v >= threshold {
                        let c = (((v - lo) / span).clamp(0.0, 1.0) * 255.0) as u8;
                        g.set([x, y, z], Voxel::from_rgba([c, c, c, 255]));
                    }
                }
            }
        }
        g
    }
}

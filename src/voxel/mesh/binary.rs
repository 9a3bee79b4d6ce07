//! Binary greedy meshing on chunk storage that keeps its occupancy as 64-bit masks.
//!
//! The idea is that of cgerikj/binary-greedy-meshing (v2, "64-bit column masks kept with the
//! chunk"), reimplemented here from its description, not from its code: a chunk is 62³
//! voxels plus the one-voxel ring copied from its neighbours, so every padded column of 64
//! voxels is one `u64`. [`MaskedChunk`] keeps two such mask sets (columns along x and along
//! y) up to date on every [`MaskedChunk::set`], so meshing never rebuilds occupancy from the
//! voxel keys: the visible faces of a slice are one AND-NOT of two neighbouring columns per
//! row, for all six directions, without transposes.
//!
//! The greedy merge is the one of [`super::greedy::greedy_quads`] (runs grown first along the
//! bit axis, then across rows; faces merge only when their keys are equal), so the quads are
//! the same as today's. With ambient occlusion on, each face carries its four corner AO
//! levels (the classic side/side/corner rule of [`super::cubes::ao_level`], read from the mask
//! bits of the layer in front of the face) and faces merge only where their AO matches and is
//! constant along the merge direction, so a merged quad interpolates exactly like the unit
//! faces it covers.

use super::cubes::ao_level;
use super::greedy::{low_bits, Quad};
use super::PaddedChunk;

/// Interior side of a masked chunk (64 bits minus the padding ring).
pub const CHUNK: u32 = 62;
/// Padded side.
const P: usize = 64;

/// A chunk of up to 62³ voxels plus its one-voxel padding ring, stored as voxel keys (0 =
/// empty; see [`super::voxel_key`]) and two occupancy mask sets kept in sync on every edit.
/// Coordinates are padded: interior voxels are at `1..=size`, the ring at 0 and `size + 1`.
#[derive(Clone, Debug, PartialEq)]
pub struct MaskedChunk {
    size: [u32; 3],
    /// Bit x of `occ_x[y + 64 z]`: padded voxel (x, y, z) is solid.
    occ_x: Vec<u64>,
    /// Bit y of `occ_y[x + 64 z]`: padded voxel (x, y, z) is solid.
    occ_y: Vec<u64>,
    /// Keys, x fastest, 64³ (voxels beyond `size + 1` stay empty).
    keys: Vec<u32>,
    /// Conservative key summary kept on every set: `Some(k)` while every key ever stored was
    /// `k` (clearing keeps it true), so merging can skip key comparisons.
    uniform: Option<u32>,
    /// A second non-zero key was stored at some point.
    mixed: bool,
}

#[inline]
fn kidx(x: usize, y: usize, z: usize) -> usize {
    x + P * (y + P * z)
}

impl MaskedChunk {
    /// An empty chunk; `None` when a side is 0 or larger than [`CHUNK`].
    pub fn new(size: [u32; 3]) -> Option<Self> {
        if size.iter().any(|&s| s == 0 || s > CHUNK) {
            return None;
        }
        Some(Self { size, occ_x: vec![0; P * P], occ_y: vec![0; P * P], keys: vec![0; P * P * P], uniform: None, mixed: false })
    }
    pub fn size(&self) -> [u32; 3] {
        self.size
    }
    /// Key at padded coordinate `p` (0 outside the padded chunk).
    #[inline]
    pub fn get(&self, p: [u32; 3]) -> u32 {
        if (0..3).any(|k| p[k] > self.size[k] + 1) {
            return 0;
        }
        self.keys[kidx(p[0] as usize, p[1] as usize, p[2] as usize)]
    }
    /// Sets padded voxel `p` to `key` (0 clears it) and updates the masks. Returns `false`
    /// (and changes nothing) outside the padded chunk. Ring voxels mirror the neighbours.
    #[inline]
    pub fn set(&mut self, p: [u32; 3], key: u32) -> bool {
        if (0..3).any(|k| p[k] > self.size[k] + 1) {
            return false;
        }
        let (x, y, z) = (p[0] as usize, p[1] as usize, p[2] as usize);
        self.keys[kidx(x, y, z)] = key;
        let (bx, by) = (1u64 << x, 1u64 << y);
        if key != 0 {
            match self.uniform {
                None if !self.mixed => self.uniform = Some(key),
                Some(k) if k != key => {
                    self.uniform = None;
                    self.mixed = true;
                }
                _ => {}
            }
            self.occ_x[y + P * z] |= bx;
            self.occ_y[x + P * z] |= by;
        } else {
            self.occ_x[y + P * z] &= !bx;
            self.occ_y[x + P * z] &= !by;
        }
        true
    }
    /// Copies a padded chunk (interior sides ≤ 62, ring included).
    pub fn from_padded(c: &PaddedChunk) -> Option<Self> {
        let mut m = Self::new(c.size)?;
        let d = c.padded_dims();
        for z in 0..d[2] {
            for y in 0..d[1] {
                let r = c.index([0, y, z]);
                for (x, &k) in c.keys[r..r + d[0] as usize].iter().enumerate() {
                    if k != 0 {
                        m.set([x as u32, y, z], k);
                    }
                }
            }
        }
        Some(m)
    }
    /// Clears the padding ring on the chunk's four sides (x and y; the layers above and below
    /// stay): the mesher then closes every side with faces, a skirt that hides the seam to a
    /// neighbour of another LOD level.
    pub fn clear_side_ring(&mut self) {
        let [sx, sy, sz] = self.size;
        for z in 0..=sz + 1 {
            for y in 0..=sy + 1 {
                for x in [0, sx + 1] {
                    self.set([x, y, z], 0);
                }
            }
            for x in 1..=sx {
                for y in [0, sy + 1] {
                    self.set([x, y, z], 0);
                }
            }
        }
    }
    /// Back to the plain padded layout.
    pub fn to_padded(&self) -> PaddedChunk {
        let mut c = PaddedChunk::new(self.size);
        let d = c.padded_dims();
        for z in 0..d[2] {
            for y in 0..d[1] {
                for x in 0..d[0] {
                    let i = c.index([x, y, z]);
                    c.keys[i] = self.keys[kidx(x as usize, y as usize, z as usize)];
                }
            }
        }
        c
    }
    /// Column masks along x (`[y + 64 z]`) and along y (`[x + 64 z]`).
    pub fn masks(&self) -> (&[u64], &[u64]) {
        (&self.occ_x, &self.occ_y)
    }
    /// `true` when both mask sets equal the masks rebuilt from the keys (a test reference).
    pub fn masks_match_keys(&self) -> bool {
        let mut ox = vec![0u64; P * P];
        let mut oy = vec![0u64; P * P];
        for z in 0..P {
            for y in 0..P {
                for x in 0..P {
                    if self.keys[kidx(x, y, z)] != 0 {
                        ox[y + P * z] |= 1 << x;
                        oy[x + P * z] |= 1 << y;
                    }
                }
            }
        }
        ox == self.occ_x && oy == self.occ_y
    }
}

/// What [`binary_quads`] produces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct QuadOptions {
    /// Bake per-corner ambient occlusion into [`Quad::ao`] (and merge only equal AO).
    pub ao: bool,
    /// Greedy merging; off gives one unit quad per visible face (the cubes mesher).
    pub merge: bool,
}

impl Default for QuadOptions {
    fn default() -> Self {
        Self { ao: false, merge: true }
    }
}

/// Per-face attributes compared for merging: key in the low 32 bits, AO code above.
#[inline(always)]
fn bit(m: u64, i: u32) -> bool {
    (m >> i) & 1 != 0
}

/// AO code of the face at bit `i` of row `j` whose front layer rows are `fr`, in the bit/row
/// frame: level of corner (db, dr) at bits `2 (db + 2 dr)`.
#[inline(always)]
fn ao_code_br(fr: &[u64; P], i: u32, j: usize) -> u8 {
    let (lo, mid, hi) = (fr[j - 1], fr[j], fr[j + 1]);
    let spread = |m: u64| m | (m << 1) | (m >> 1);
    let occl = spread(lo) | spread(hi) | (mid << 1) | (mid >> 1);
    if !bit(occl, i) {
        return 0xFF;
    }
    let mut code = 0u8;
    for dr in 0..2u32 {
        let row = if dr == 1 { hi } else { lo };
        for db in 0..2u32 {
            let ib = if db == 1 { i + 1 } else { i - 1 };
            let l = ao_level(bit(mid, ib), bit(row, i), bit(row, ib));
            code |= l << (2 * (db + 2 * dr));
        }
    }
    code
}

/// Swaps the roles of the two in-plane axes of an AO code (corner (a, b) ↔ (b, a)).
#[inline(always)]
fn swap_code(c: u8) -> u8 {
    // corners 0 = (0,0), 1 = (1,0), 2 = (0,1), 3 = (1,1): swap corners 1 and 2
    (c & 0b1100_0011) | ((c >> 2) & 0b0000_1100) | ((c << 2) & 0b0011_0000)
}

/// `true` when the AO of a bit/row-frame code is the same at both ends along the bit axis
/// (`along_bits`) or along the row axis.
#[inline(always)]
fn code_constant(c: u8, along_bits: bool) -> bool {
    let l = |db: u32, dr: u32| (c >> (2 * (db + 2 * dr))) & 3;
    if along_bits {
        l(0, 0) == l(1, 0) && l(0, 1) == l(1, 1)
    } else {
        l(0, 0) == l(0, 1) && l(1, 0) == l(1, 1)
    }
}

/// Quads of the chunk interior (see the module doc). Appends to `out`; quad coordinates are
/// chunk-local and unpadded, like [`super::greedy::greedy_quads`].
pub fn binary_quads(c: &MaskedChunk, opts: QuadOptions, out: &mut Vec<Quad>) {
    match (opts.ao, c.uniform.is_some()) {
        (false, false) => quads_impl::<false, false>(c, opts.merge, out),
        (false, true) => quads_impl::<false, true>(c, opts.merge, out),
        (true, false) => quads_impl::<true, false>(c, opts.merge, out),
        (true, true) => quads_impl::<true, true>(c, opts.merge, out),
    }
}

fn quads_impl<const AO: bool, const UNI: bool>(c: &MaskedChunk, merge: bool, out: &mut Vec<Quad>) {
    let s = c.size.map(|v| v as usize);
    let ukey = c.uniform.unwrap_or(0) as u64;
    let keys = &c.keys[..];
    let mut rows = [0u64; P];
    let mut fr = [0u64; P];
    for face in 0..6u8 {
        let a = (face / 2) as usize;
        let positive = face % 2 == 1;
        // occupancy set whose bits run in-plane; column index = d * sd + r * sr
        let (occ, bits_axis, rows_axis, sd, sr) = match a {
            0 => (&c.occ_y[..], 1usize, 2usize, 1usize, P),
            1 => (&c.occ_x[..], 0, 2, 1, P),
            _ => (&c.occ_x[..], 0, 1, P, 1),
        };
        // key index = i * ki + r * kr + d * kd
        let (ki, kr, kd) = match a {
            0 => (P, P * P, 1),
            1 => (1, P * P, P),
            _ => (1, P, P * P),
        };
        let (nb, nr) = (s[bits_axis], s[rows_axis]);
        let interior = low_bits(nb as u32) << 1;
        for d in 1..=s[a] {
            let dn = if positive { d + 1 } else { d - 1 };
            let mut any = 0u64;
            for r in 1..=nr {
                let m = occ[d * sd + r * sr] & !occ[dn * sd + r * sr] & interior;
                rows[r] = m;
                any |= m;
            }
            if any == 0 {
                continue;
            }
            if AO {
                for r in 0..=nr + 1 {
                    fr[r] = occ[dn * sd + r * sr];
                }
            }
            let kbase = d * kd;
            let attr = |i: u32, j: usize| -> u64 {
                let k = if UNI { ukey } else { keys[i as usize * ki + j * kr + kbase] as u64 };
                if AO {
                    k | ((ao_code_br(&fr, i, j) as u64) << 32)
                } else {
                    k
                }
            };
            let mut emit = |i0: u32, j: usize, wb: u32, hr: u32, at: u64| {
                let key = at as u32;
                let code = if AO { (at >> 32) as u8 } else { 0xFF };
                let (b0, r0, d0) = (i0 - 1, j as u32 - 1, d as u32 - 1);
                let q = match a {
                    0 => Quad { face, min: [d0, b0, r0], w: wb, h: hr, key, ao: code },
                    1 => Quad { face, min: [b0, d0, r0], w: hr, h: wb, key, ao: swap_code(code) },
                    _ => Quad { face, min: [b0, r0, d0], w: wb, h: hr, key, ao: code },
                };
                out.push(q);
            };
            for j in 1..=nr {
                while rows[j] != 0 {
                    let i0 = rows[j].trailing_zeros();
                    let at0 = attr(i0, j);
                    if !merge {
                        rows[j] &= rows[j] - 1;
                        emit(i0, j, 1, 1, at0);
                        continue;
                    }
                    let (grow_b, grow_r) = if AO {
                        let code = (at0 >> 32) as u8;
                        (code_constant(code, true), code_constant(code, false))
                    } else {
                        (true, true)
                    };
                    let mut w = 1u32;
                    if grow_b {
                        let run = (rows[j] >> i0).trailing_ones();
                        if UNI && !AO {
                            w = run;
                        } else {
                            while w < run && attr(i0 + w, j) == at0 {
                                w += 1;
                            }
                        }
                    }
                    let bits = low_bits(w) << i0;
                    let mut h = 1usize;
                    if grow_r {
                        while j + h <= nr && rows[j + h] & bits == bits && ((UNI && !AO) || (i0..i0 + w).all(|t| attr(t, j + h) == at0)) {
                            h += 1;
                        }
                    }
                    for r in &mut rows[j..j + h] {
                        *r &= !bits;
                    }
                    emit(i0, j, w, h as u32, at0);
                }
            }
        }
    }
}

/// AO level (0..=3) of corner (du, dv) of a quad (along its u, v axes).
#[inline]
pub fn quad_corner_ao(q: &Quad, du: u32, dv: u32) -> u8 {
    (q.ao >> (2 * (du + 2 * dv))) & 3
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn swap_code_swaps_corners() {
        // corner (1,0) level 1, (0,1) level 2, others 3
        let c = 3 | (1 << 2) | (2 << 4) | (3 << 6);
        let s = swap_code(c);
        assert_eq!(s, 3 | (2 << 2) | (1 << 4) | (3 << 6));
        assert_eq!(swap_code(s), c);
    }

    #[test]
    fn edits_keep_masks_in_sync() {
        let mut c = MaskedChunk::new([62, 40, 17]).expect("size");
        let mut x = 0x1234_5678_9abc_def1u64;
        for _ in 0..20_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let p = [(x % 64) as u32, ((x >> 8) % 42) as u32, ((x >> 16) % 19) as u32];
            let key = if (x >> 30) & 1 == 0 { 0 } else { 1 + ((x >> 40) % 5) as u32 };
            assert!(c.set(p, key));
        }
        assert!(c.masks_match_keys());
        assert!(c.set([63, 0, 0], 0), "x = 63 is the ring of a 62-wide chunk");
        assert!(!c.set([64, 0, 0], 1));
        assert!(!c.set([0, 42, 0], 1));
        assert!(c.masks_match_keys());
        let back = MaskedChunk::from_padded(&c.to_padded()).expect("size");
        assert_eq!(back, c);
    }
}

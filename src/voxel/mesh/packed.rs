//! Quads packed at 8 bytes for the GPU (drawn by vertex pulling, `shaders/terrain_draw.vert`):
//!
//! | word | bits | field |
//! |---|---|---|
//! | 0 | 0..6, 6..12, 12..18 | `min` x, y, z in the chunk (0..=61) |
//! | 0 | 18..24, 24..30 | `w - 1`, `h - 1` (1..=62 along u = (a+1)%3, v = (a+2)%3) |
//! | 1 | 0..3 | face (0 = -x, 1 = +x, 2 = -y, 3 = +y, 4 = -z, 5 = +z) |
//! | 1 | 3..11 | baked AO, 2 bits per corner (`Quad::ao`, 0xFF = unoccluded) |
//! | 1 | 16..32 | colour index into the palette (RGBA8 keys) |
//!
//! A chunk's quads are stored sorted by face, so its six face ranges are `first + prefix`.

use std::collections::HashMap;

use super::greedy::Quad;

/// Colours of the packed quads: palette index <-> voxel key (RGBA8, little-endian).
#[derive(Clone, Debug, Default)]
pub struct Palette {
    pub keys: Vec<u32>,
    index: HashMap<u32, u16>,
}

impl Palette {
    pub const MAX: usize = 1 << 16;
    /// The index of `key`, added when new; `None` when the palette is full.
    pub fn index_of(&mut self, key: u32) -> Option<u16> {
        if let Some(&i) = self.index.get(&key) {
            return Some(i);
        }
        if self.keys.len() >= Self::MAX {
            return None;
        }
        let i = self.keys.len() as u16;
        self.keys.push(key);
        self.index.insert(key, i);
        Some(i)
    }
}

/// Packs one quad (chunk-local `min` < 64, `w`, `h` in 1..=64).
#[inline]
pub fn pack_quad(q: &Quad, colour: u16) -> [u32; 2] {
    let w0 = q.min[0] | (q.min[1] << 6) | (q.min[2] << 12) | ((q.w - 1) << 18) | ((q.h - 1) << 24);
    let w1 = q.face as u32 | ((q.ao as u32) << 3) | ((colour as u32) << 16);
    [w0, w1]
}

/// Unpacks [`pack_quad`]: the quad (with the palette index as `key`).
#[inline]
pub fn unpack_quad(p: [u32; 2]) -> Quad {
    let f = |s: u32| (p[0] >> s) & 63;
    Quad { face: (p[1] & 7) as u8, min: [f(0), f(6), f(12)], w: f(18) + 1, h: f(24) + 1, key: p[1] >> 16, ao: ((p[1] >> 3) & 0xFF) as u8 }
}

/// A chunk's quads packed and sorted by face, with the count of each face.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PackedChunk {
    pub quads: Vec<[u32; 2]>,
    pub face_counts: [u32; 6],
}

/// Packs `quads` (sorted by face here; order within a face kept). Colours missing from a full
/// palette get index 0 and are counted in the second result.
pub fn pack_chunk(quads: &[Quad], palette: &mut Palette) -> (PackedChunk, usize) {
    let mut out = PackedChunk { quads: Vec::with_capacity(quads.len()), face_counts: [0; 6] };
    let mut missing = 0;
    for f in 0..6u8 {
        for q in quads.iter().filter(|q| q.face == f) {
            let c = palette.index_of(q.key).unwrap_or_else(|| {
                missing += 1;
                0
            });
            out.quads.push(pack_quad(q, c));
            out.face_counts[f as usize] += 1;
        }
    }
    (out, missing)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pack_round_trips_every_field_extreme() {
        for (face, min, w, h, ao) in [(0u8, [0, 0, 0], 1, 1, 0xFFu8), (5, [61, 61, 61], 62, 62, 0), (3, [7, 33, 60], 2, 61, 0b1001_0110)] {
            let q = Quad { face, min, w, h, key: 0xABCD, ao };
            let p = pack_quad(&q, 0xABCD);
            assert_eq!(unpack_quad(p), q);
        }
    }
}

//! The static shadow map's time-sliced rebuild. A streamed terrain changes the static map
//! often: chunks arrive, and the window (and with it the map's origin) follows the camera.
//! Drawing the whole terrain into the map again in one frame made those the slowest frames of
//! a fly-through. Such a rebuild instead goes into the second of two persistent maps over
//! several frames: the first slice clears it and draws the meshes, volumes and point clouds
//! with the terrain's first slots, each later slice the next slots (the meshed terrain's chunk
//! slots, about `ShadowSettings::rebuild_quads` quads a frame; the ray-marched window volume's
//! face-list blocks in `VOLUME_REBUILD_SLICES` ranges). Meanwhile the previous map keeps lighting,
//! with the matrices and the origin it was drawn with; the maps swap on the last slice. A
//! change during a rebuild does not restart it (so a rebuild always finishes while the terrain
//! streams): another rebuild follows it.
//!
//! Everything else (no streamed terrain, cascades, auto-refresh, the first map, a new size, an
//! explicit invalidation) renders the whole map at once into the lit map, as before.
#![deny(unsafe_code)]
use crate::gpu_types::ShadowConstants;
use glam::{DVec3, Mat4};
use std::ops::Range;

/// The two persistent maps' graph names (`ShadowMapInput::lit` and `MapDraw::map` index it).
pub const MAP_NAMES: [&str; 2] = ["shadow.map", "shadow.map.next"];

/// What a map is drawn with: the shadow frame's key, atlas size, constants, origin and cells.
#[derive(Clone, Debug)]
pub struct MapSetup {
    pub key: u64,
    pub size: (u32, u32),
    pub constants: ShadowConstants,
    pub origin: DVec3,
    pub cells: Vec<Mat4>,
}

/// This frame's drawing into one of the maps.
#[derive(Clone, Debug, PartialEq)]
pub struct MapDraw {
    /// Which map (index into `MAP_NAMES`).
    pub map: usize,
    /// The map is cleared and the meshes, volumes and point clouds are drawn (the frame's own
    /// setup); otherwise only terrain slots are added.
    pub first: bool,
    /// The streamed terrain's slots drawn (the meshed terrain's chunk slots, or the window
    /// volume's face-list blocks; None: all of them).
    pub slots: Option<Range<u32>>,
    /// The cells and the origin the terrain is drawn with (the rebuild's).
    pub cells: Vec<Mat4>,
    pub origin: DVec3,
}

impl MapDraw {
    /// The whole map into `map` at once, with `cells` around `origin`.
    pub fn whole(map: usize, cells: &[Mat4], origin: DVec3) -> Self {
        Self { map, first: true, slots: None, cells: cells.to_vec(), origin }
    }
}

/// One frame's plan: the map lighting reads (after this frame's drawing), what is drawn, and
/// the constants lighting reads (the lit map's geometry, this frame's filter settings).
#[derive(Clone, Debug)]
pub struct ShadowPlan {
    pub lit: usize,
    pub draw: Option<MapDraw>,
    pub constants: ShadowConstants,
}

struct Build {
    setup: MapSetup,
    slices: Vec<Range<u32>>,
    next: usize,
}

/// The two maps' state, kept by the renderer across frames.
#[derive(Default)]
pub struct ShadowRebuild {
    lit: usize,
    /// What the lit map holds (None: nothing yet, or invalidated).
    lit_map: Option<MapSetup>,
    build: Option<Build>,
    /// The map must be drawn again (new terrain chunks): sliced where slicing applies.
    dirty: bool,
    /// Something changed during the rebuild in progress: another follows it.
    again: bool,
}

impl ShadowRebuild {
    /// The lit map is no longer valid: the next frame renders the whole map at once.
    pub fn invalidate(&mut self) {
        (self.lit_map, self.build, self.dirty, self.again) = (None, None, false, false);
    }

    /// The map must be drawn again (by a sliced rebuild where that applies).
    pub fn mark_dirty(&mut self) {
        self.dirty = true;
    }

    /// Which map (index into `MAP_NAMES`) lights the frames.
    pub fn lit(&self) -> usize {
        self.lit
    }

    /// Whether a rebuild is in progress or due (the lit map is not this frame's).
    pub fn rebuilding(&self) -> bool {
        self.build.is_some() || self.dirty || self.again
    }

    /// This frame's plan for `target` (this frame's setup): `render`, the map's contents
    /// changed (its key, or auto-refresh); `sliced`, this frame may continue or start a sliced
    /// rebuild (a streamed terrain, a static map, no auto-refresh); `slices` splits the
    /// terrain's slots for a rebuild with that setup (called when one starts).
    pub fn plan(&mut self, target: &MapSetup, render: bool, sliced: bool, eye: DVec3, slices: impl FnOnce(&MapSetup) -> Vec<Range<u32>>) -> ShadowPlan {
        let render = render || std::mem::take(&mut self.dirty);
        let valid = self.lit_map.as_ref().is_some_and(|m| m.size == target.size);
        if !sliced || !valid {
            (self.build, self.again) = (None, false);
            let draw = (render || !valid).then(|| {
                self.lit_map = Some(target.clone());
                MapDraw::whole(self.lit, &target.cells, target.origin)
            });
            return ShadowPlan { lit: self.lit, draw, constants: self.lighting_constants(target, eye) };
        }
        if render {
            match self.build {
                Some(_) => self.again = true,
                None => {
                    let mut s = slices(target);
                    if s.is_empty() {
                        s.push(0..0);
                    }
                    self.build = Some(Build { setup: target.clone(), slices: s, next: 0 });
                }
            }
        }
        let mut draw = None;
        if let Some(b) = self.build.as_mut() {
            let k = b.next;
            b.next += 1;
            draw = Some(MapDraw { map: 1 - self.lit, first: k == 0, slots: Some(b.slices[k].clone()), cells: b.setup.cells.clone(), origin: b.setup.origin });
            if b.next == b.slices.len() {
                self.lit = 1 - self.lit;
                self.lit_map = self.build.take().map(|b| b.setup);
                self.dirty = std::mem::take(&mut self.again);
            }
        }
        ShadowPlan { lit: self.lit, draw, constants: self.lighting_constants(target, eye) }
    }

    /// This frame's constants where the lit map was drawn with this frame's setup; otherwise
    /// the lit map's matrices, texel sizes and light index, its origin's offset from `eye`,
    /// and this frame's strength and PCF.
    fn lighting_constants(&self, target: &MapSetup, eye: DVec3) -> ShadowConstants {
        match self.lit_map.as_ref() {
            Some(lit) if lit.key != target.key => {
                let mut c = lit.constants;
                let o = (eye - lit.origin).as_vec3();
                c.camera_offset = [o.x, o.y, o.z, lit.constants.camera_offset[3]];
                c.params[..3].copy_from_slice(&target.constants.params[..3]);
                c
            }
            _ => target.constants,
        }
    }
}

/// Slices of a rebuild of the streamed window volume's shadows (its face-list blocks).
pub const VOLUME_REBUILD_SLICES: u32 = 32;

/// `0..n` in `k` contiguous ranges of (nearly) equal length (fewer when `n < k`).
pub fn equal_slices(n: u32, k: u32) -> Vec<Range<u32>> {
    let len = n.div_ceil(k.max(1)).max(1);
    (0..n.div_ceil(len)).map(|i| i * len..((i + 1) * len).min(n)).collect()
}

/// Splits `weights` (terrain quads each slot draws into the map) into contiguous ranges of
/// about `budget` quads (a range holds at least one slot; a slot heavier than the budget is a
/// range of its own); together they cover every slot.
pub fn split_slots(weights: &[u64], budget: u64) -> Vec<Range<u32>> {
    let mut out = Vec::new();
    let (mut start, mut acc) = (0usize, 0u64);
    for (s, &w) in weights.iter().enumerate() {
        if acc > 0 && acc + w > budget {
            out.push(start as u32..s as u32);
            (start, acc) = (s, 0);
        }
        acc += w;
    }
    out.push(start as u32..weights.len() as u32);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn setup(key: u64, x: f64) -> MapSetup {
        let mut constants = ShadowConstants::default();
        constants.light_view_proj[3][0] = key as f32;
        constants.camera_offset[3] = 0.0;
        MapSetup { key, size: (64, 64), constants, origin: DVec3::new(x, 0.0, 0.0), cells: vec![Mat4::from_scale(glam::Vec3::splat(key as f32))] }
    }
    fn three(_: &MapSetup) -> Vec<Range<u32>> {
        vec![0..2, 2..5, 5..6]
    }

    #[test]
    fn splits_follow_the_budget_and_cover_every_slot() {
        assert_eq!(split_slots(&[5, 5, 5, 5, 5], 10), vec![0..2, 2..4, 4..5]);
        assert_eq!(split_slots(&[0, 30, 0, 0, 4, 4, 4], 10), vec![0..2, 2..6, 6..7]);
        assert_eq!(split_slots(&[0, 0, 0], 10), vec![0..3]);
        assert_eq!(split_slots(&[], 10), vec![0..0]);
        assert_eq!(equal_slices(128, 8), (0..8).map(|i| i * 16..i * 16 + 16).collect::<Vec<_>>());
        assert_eq!(equal_slices(10, 4), vec![0..3, 3..6, 6..9, 9..10]);
        assert_eq!(equal_slices(2, 8), vec![0..1, 1..2]);
    }

    #[test]
    fn a_sliced_rebuild_lights_with_the_old_map_until_its_last_slice() {
        let mut r = ShadowRebuild::default();
        let eye = DVec3::new(10.0, 0.0, 0.0);
        // the first map: whole, at once, into map 0
        let p = r.plan(&setup(1, 0.0), true, true, eye, three);
        assert_eq!(p.draw.as_ref().map(|d| (d.map, d.first, d.slots.clone())), Some((0, true, None)));
        assert_eq!(p.lit, 0);
        // unchanged: nothing drawn
        assert!(r.plan(&setup(1, 0.0), false, true, eye, three).draw.is_none());
        // the origin moves (key 2): three slices into map 1, map 0 lights with its own origin
        let p = r.plan(&setup(2, 4.0), true, true, eye, three);
        let d = p.draw.clone().expect("slice 0");
        assert_eq!((d.map, d.first, d.slots, d.origin.x), (1, true, Some(0..2), 4.0));
        assert_eq!((p.lit, p.constants.camera_offset[0], p.constants.light_view_proj[3][0]), (0, 10.0, 1.0));
        assert!(r.rebuilding());
        // new chunks meanwhile: the rebuild goes on (not restarted), then another follows
        r.mark_dirty();
        let p = r.plan(&setup(2, 4.0), false, true, eye, three);
        assert_eq!(p.draw.as_ref().map(|d| (d.map, d.first, d.slots.clone())), Some((1, false, Some(2..5))));
        assert_eq!(p.lit, 0);
        let p = r.plan(&setup(2, 4.0), false, true, eye, three);
        assert_eq!(p.draw.as_ref().map(|d| (d.map, d.slots.clone())), Some((1, Some(5..6))));
        // the last slice: map 1 lights, with this frame's constants
        assert_eq!((p.lit, p.constants.camera_offset[0], p.constants.light_view_proj[3][0]), (1, 0.0, 2.0));
        assert!(r.rebuilding(), "the change during the rebuild is still due");
        let p = r.plan(&setup(2, 4.0), false, true, eye, three);
        assert_eq!(p.draw.as_ref().map(|d| (d.map, d.first)), Some((0, true)));
        for _ in 0..2 {
            r.plan(&setup(2, 4.0), false, true, eye, three);
        }
        assert!(!r.rebuilding());
        // not sliced (e.g. cascades): whole, at once, into the lit map
        let p = r.plan(&setup(3, 0.0), true, false, eye, three);
        assert_eq!(p.draw.as_ref().map(|d| (d.map, d.first, d.slots.clone())), Some((0, true, None)));
        // invalidated: whole, at once, even when sliced
        r.invalidate();
        let p = r.plan(&setup(3, 0.0), false, true, eye, three);
        assert_eq!(p.draw.as_ref().map(|d| (d.map, d.slots.clone())), Some((0, None)));
        // a new size: whole, at once
        let mut big = setup(4, 0.0);
        big.size = (128, 128);
        assert_eq!(r.plan(&big, true, true, eye, three).draw.map(|d| d.slots), Some(None));
    }
}

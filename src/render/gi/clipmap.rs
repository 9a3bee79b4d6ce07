//! GI clipmaps (issue #12, `GiLayout::Clipmap`): `GiSettings::clip_levels` cubes of
//! `resolution`³ voxels centred on the camera, level l with voxels 2^l times the finest
//! (`GiSettings::clip_voxel`), so a few levels reach far at a fixed memory cost (Panteleev,
//! "Practical Real-Time Voxel-Based Global Illumination for Current GPUs", GTC 2014).
//!
//! - **Placement.** A level's corner sits on its own grid of `SNAP` voxels, half a level from
//!   the camera: it moves in steps of `SNAP` voxels, and each level sees the same world voxels
//!   whatever the path the camera took (a scroll ends as a fresh voxelization would).
//! - **Scrolling.** When the camera has left a level's step, the voxels the level keeps are
//!   copied, shifted, into its second volume (a transfer copy of 8 bytes a voxel), and only the
//!   slabs that came into the level are voxelized, each into a scratch volume copied into place.
//!   The levels are stored unwrapped rather than with toroidal addressing: the copy costs a
//!   few MiB of bandwidth per scroll, and in exchange the injection, its shadow march, the mips
//!   and the trace read each level as the bounded volume is read (docs/DESIGN-NOTES.md, "GI:
//!   clipmaps").
//! - **Round-robin.** One level is voxelized per frame (a scroll, or a whole level after the
//!   meshes, the scene's volumes or the terrain changed), the one next in turn among those that
//!   need it; the first frame voxelizes every level. A change of the lights re-injects every
//!   level in the same frame.
//!
//! The graph passes are in `clipmap_passes`.
#![deny(unsafe_code)]
use crate::render::voxel_volume::{VoxelVolume, VoxelizeGeometry};
use crate::voxel::voxelize::GridMapping;
use crate::vk::{GfxResult, Gpu};
use glam::{DVec3, IVec3};

/// Level voxels per step of a level's corner.
pub const SNAP: i32 = 4;

/// What a frame does with one level's voxels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LevelUpdate {
    /// Voxelized from scratch (into a cleared volume).
    Whole,
    /// The kept voxels copied from the other volume, shifted by `shift` level voxels (the
    /// new corner minus the old), and the new slabs voxelized.
    Scroll { shift: IVec3 },
}

/// A box of texels: offset and extent.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TexelBox {
    pub offset: [u32; 3],
    pub extent: [u32; 3],
}

impl TexelBox {
    pub fn voxels(&self) -> u64 {
        self.extent.iter().map(|&e| e as u64).product()
    }
}

/// A copy between two volumes: source offset, destination offset, extent (texels).
pub type CopyRegion = ([i32; 3], [i32; 3], [u32; 3]);

/// How a scroll by `shift` fills a level of `res`³: the copy of the kept voxels (source offset,
/// destination offset, extent) and the slabs to voxelize (in the new volume's texels; slabs
/// of two axes overlap in their corner, voxelized twice alike). None: nothing is kept.
pub fn scroll_regions(res: u32, shift: IVec3) -> Option<(CopyRegion, Vec<TexelBox>)> {
    let s = shift.to_array();
    if s.iter().any(|&d| d.unsigned_abs() >= res) {
        return None;
    }
    let copy = (s.map(|d| d.max(0)), s.map(|d| (-d).max(0)), s.map(|d| res - d.unsigned_abs()));
    let slabs = (0..3)
        .filter(|&k| s[k] != 0)
        .map(|k| {
            let (mut offset, mut extent) = ([0; 3], [res; 3]);
            let n = s[k].unsigned_abs();
            offset[k] = if s[k] > 0 { res - n } else { 0 };
            extent[k] = n;
            TexelBox { offset, extent }
        })
        .collect();
    Some((copy, slabs))
}

/// One level: its corner (level voxels; None until voxelized), its two volumes (the current
/// one and the one the next scroll copies into).
pub struct ClipLevel {
    pub corner: Option<IVec3>,
    volumes: [VoxelVolume; 2],
    current: usize,
    /// Voxelized again whole when its turn comes (the meshes, volumes or terrain changed).
    pub dirty: bool,
}

impl ClipLevel {
    /// The volume holding the level's voxels (after this frame's update).
    pub fn current(&self) -> &VoxelVolume {
        &self.volumes[self.current]
    }
    /// The other volume (a scroll's source this frame).
    pub fn previous(&self) -> &VoxelVolume {
        &self.volumes[1 - self.current]
    }
    pub fn current_index(&self) -> usize {
        self.current
    }
}

/// What the frame does: per updated level its update, and whether every level is injected.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ClipFrame {
    pub updates: Vec<(usize, LevelUpdate)>,
    pub inject_all: bool,
}

/// Counters of what the clipmap voxelized (tests, `bench frame`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ClipStats {
    pub whole: u64,
    pub scrolls: u64,
    /// Voxels the scrolls' slabs voxelized.
    pub slab_voxels: u64,
}

/// Uniform block of the clipmap trace (`ClipBlock` in gi_trace.comp): per level its corner
/// relative to the camera (xyz) and voxel size (w).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GiClipConstants {
    pub corner: [[f32; 4]; 6],
}

pub struct GiClipmap {
    /// The scene's meshes (None: it has none, e.g. the terrain alone).
    pub geometry: Option<VoxelizeGeometry>,
    pub resolution: u32,
    /// Voxel size of level 0.
    pub voxel: f64,
    pub levels: Vec<ClipLevel>,
    /// Where a scroll's slabs are voxelized before they are copied into place.
    pub scratch: VoxelVolume,
    cursor: usize,
    pub scene_key: u64,
    pub material_key: u64,
    /// `volumes_key` of the scene volumes and the terrain's state last voxelized.
    pub volumes_key: u64,
    pub light_key: Option<u64>,
    pub stats: ClipStats,
}

/// The corner (level voxels) level `voxel`-sized voxels put around `eye`: on the level's grid
/// of `SNAP` voxels, the step holding the eye half a level from the corner.
pub fn wanted_corner(eye: DVec3, voxel: f64, res: u32) -> IVec3 {
    let step = SNAP as f64 * voxel;
    let cell = (eye / step).floor();
    let c = cell * SNAP as f64 - DVec3::splat((res / 2) as f64);
    IVec3::new(c.x as i32, c.y as i32, c.z as i32)
}

impl GiClipmap {
    /// The level resolution a clipmap takes for `resolution` (a power of two in 16..=256).
    pub fn resolution_for(resolution: u32) -> u32 {
        resolution.clamp(16, 256).next_power_of_two()
    }

    /// The finest voxel size a clipmap takes for `voxel` (at least 1e-4).
    pub fn voxel_for(voxel: f64) -> f64 {
        voxel.max(1e-4)
    }

    pub fn new(gpu: &Gpu, geometry: Option<VoxelizeGeometry>, resolution: u32, levels: u32, voxel: f64) -> GfxResult<Self> {
        let res = Self::resolution_for(resolution);
        let dims = [res; 3];
        let levels = (0..levels)
            .map(|l| Ok(ClipLevel { corner: None, volumes: [VoxelVolume::new(gpu, &format!("gi.clip{l}.a"), dims)?, VoxelVolume::new(gpu, &format!("gi.clip{l}.b"), dims)?], current: 0, dirty: true }))
            .collect::<GfxResult<Vec<_>>>()?;
        Ok(Self {
            geometry,
            resolution: res,
            voxel: Self::voxel_for(voxel),
            levels,
            scratch: VoxelVolume::new(gpu, "gi.clip.scratch", dims)?,
            cursor: 0,
            scene_key: 0,
            material_key: 0,
            volumes_key: 0,
            light_key: None,
            stats: ClipStats::default(),
        })
    }

    pub fn level_voxel(&self, l: usize) -> f64 {
        self.voxel * (1u64 << l) as f64
    }

    /// Level l's grid (its current corner; the wanted one before the first voxelization).
    pub fn mapping(&self, l: usize, eye: DVec3) -> GridMapping {
        let corner = self.levels[l].corner.unwrap_or_else(|| wanted_corner(eye, self.level_voxel(l), self.resolution));
        self.mapping_at(l, corner, [0; 3], [self.resolution; 3])
    }

    /// The grid of the box `offset`..`offset + extent` of level l placed at `corner`.
    pub fn mapping_at(&self, l: usize, corner: IVec3, offset: [u32; 3], extent: [u32; 3]) -> GridMapping {
        let v = self.level_voxel(l);
        let o = (corner.as_dvec3() + DVec3::from(offset.map(f64::from))) * v;
        GridMapping { origin: [o.x as f32, o.y as f32, o.z as f32], voxel_size: [v as f32; 3], dims: extent }
    }

    /// Mip levels of each level's radiance volume (down to 1³).
    pub fn mips(&self) -> u32 {
        self.resolution.ilog2() + 1
    }

    /// Plans the frame for a camera at `eye` (`inject`: the lights changed): which level is
    /// voxelized, and how. Moves the planned levels' corners and volumes.
    pub fn plan(&mut self, eye: DVec3, inject: bool) -> ClipFrame {
        let res = self.resolution;
        let n = self.levels.len();
        let fresh = self.levels.iter().any(|l| l.corner.is_none());
        let mut updates = Vec::new();
        for k in 0..n {
            let l = (self.cursor + k) % n;
            let want = wanted_corner(eye, self.level_voxel(l), res);
            let level = &mut self.levels[l];
            // A scroll's slabs, None for a whole voxelization.
            let slabs = match level.corner {
                _ if level.dirty || fresh => None,
                Some(c) if c != want => scroll_regions(res, want - c).map(|(_, slabs)| (want - c, slabs)),
                _ => continue,
            };
            let update = match slabs {
                Some((shift, slabs)) => {
                    self.stats.scrolls += 1;
                    self.stats.slab_voxels += slabs.iter().map(TexelBox::voxels).sum::<u64>();
                    LevelUpdate::Scroll { shift }
                }
                None => {
                    self.stats.whole += 1;
                    LevelUpdate::Whole
                }
            };
            level.corner = Some(want);
            level.dirty = false;
            level.current = 1 - level.current;
            updates.push((l, update));
            if !fresh {
                self.cursor = (l + 1) % n;
                break;
            }
        }
        ClipFrame { updates, inject_all: inject || fresh }
    }

    /// Whether a level still waits for its voxelization (after a change, one level a frame).
    pub fn pending(&self) -> bool {
        self.levels.iter().any(|l| l.dirty || l.corner.is_none())
    }

    /// Every level is voxelized again, one a frame.
    pub fn mark_dirty(&mut self) {
        self.levels.iter_mut().for_each(|l| l.dirty = true);
    }

    /// The trace's uniform block for a camera at `eye`.
    pub fn constants(&self, eye: DVec3) -> GiClipConstants {
        let mut c = GiClipConstants::default();
        for l in 0..self.levels.len().min(6) {
            let m = self.mapping(l, eye);
            let o = DVec3::from(m.origin.map(f64::from)) - eye;
            c.corner[l] = [o.x as f32, o.y as f32, o.z as f32, m.voxel_size[0]];
        }
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scroll_copies_what_stays_and_voxelizes_the_slabs_that_came_in() {
        let (copy, slabs) = scroll_regions(64, IVec3::new(4, 0, -8)).unwrap();
        assert_eq!(copy, ([4, 0, 0], [0, 0, 8], [60, 64, 56]));
        assert_eq!(slabs, vec![TexelBox { offset: [60, 0, 0], extent: [4, 64, 64] }, TexelBox { offset: [0, 0, 0], extent: [64, 64, 8] }]);
        // Every texel of the new volume is copied or in a slab.
        let covered = |p: [u32; 3]| {
            let in_copy = (0..3).all(|k| p[k] >= copy.1[k] as u32 && p[k] < copy.1[k] as u32 + copy.2[k]);
            in_copy || slabs.iter().any(|b| (0..3).all(|k| p[k] >= b.offset[k] && p[k] < b.offset[k] + b.extent[k]))
        };
        assert!((0..64).step_by(3).all(|x| (0..64).step_by(5).all(|y| (0..64).all(|z| covered([x, y, z])))));
        assert!(scroll_regions(64, IVec3::new(0, 64, 0)).is_none(), "a jump of a whole level keeps nothing");
        assert_eq!(scroll_regions(64, IVec3::ZERO).unwrap().1, vec![]);
    }

    #[test]
    fn levels_are_centred_on_the_camera_on_their_own_step_grid() {
        let c = wanted_corner(DVec3::new(10.3, -0.1, 0.0), 0.25, 64);
        // The step is 1 m: cell (10, -1, 0) -> corner = cell * 4 - 32 voxels.
        assert_eq!(c, IVec3::new(8, -36, -32));
        // A sub-step move keeps the corner; each level is coarser and still holds the eye.
        assert_eq!(wanted_corner(DVec3::new(10.9, -0.9, 0.5), 0.25, 64), c);
        for l in 0..6 {
            let v = 0.25 * (1 << l) as f64;
            let eye = DVec3::new(123.4, -56.7, 8.9);
            let lo = wanted_corner(eye, v, 64).as_dvec3() * v;
            assert!((0..3).all(|k| eye[k] - lo[k] >= 28.0 * v && eye[k] - lo[k] <= 36.0 * v), "level {l}");
        }
    }
}

//! The clipmap's graph passes (`clipmap`): for the level updated this frame, its scroll (the
//! kept voxels copied, each new slab voxelized into the scratch volume and copied into place)
//! or its whole voxelization, each with the scene's colour volumes and the terrain window added
//! (`passes::gi_volume_voxels`); then the injection and isotropic mips of every level whose
//! voxels or lights changed, into one radiance image holding the levels stacked along z, and
//! its mips. Returns what the trace reads.
#![deny(unsafe_code)]
use super::clipmap::{scroll_regions, ClipFrame, GiClipmap, LevelUpdate};
use super::voxelize::{add_scene_volumes, GiSceneVolume};
use super::{inject_push, trace_push, GiPassInputs, GiTrace, RADIANCE_FORMAT};
use crate::graph::{Graph, Handle, Image, ImageDesc, PassId};
use crate::render::frame::VoxelPasses;
use crate::render::passes::gi_inject::{GiInjectInputs, GiPasses};
use crate::render::passes::voxelize_gpu::{MeshSelection, VoxelizeContent, VoxelizeGpuInputs, VoxelizeGpuOutputs, VoxelizeGpuPass, VoxelizeGpuSettings};
use crate::vk::Access;
use crate::voxel::voxelize::GridMapping;

/// What one frame does with the clipmap.
pub struct GiClipInput<'a> {
    pub clipmap: &'a GiClipmap,
    pub frame: ClipFrame,
    /// With temporal accumulation: this frame's camera and the previous frame's.
    pub temporal: Option<(crate::render::passes::taa::TaaFrame, Option<crate::render::passes::taa::TaaFrame>)>,
}

/// Voxelizes the meshes and `volumes` into the grid `mapping` of `target` (cleared first).
fn voxelize<'a>(g: &mut Graph<'a>, voxelizer: &'a VoxelizeGpuPass, passes: &'a GiPasses, cm: &'a GiClipmap, mapping: GridMapping, target: (Handle<Image>, Handle<Image>), volumes: &[GiSceneVolume<'a>]) -> VoxelizeGpuOutputs {
    let mut out = match &cm.geometry {
        Some(geometry) => {
            let inputs = VoxelizeGpuInputs { geometry, content: VoxelizeContent::Albedo, mapping, color: target.0, normal: target.1, clear: true, meshes: MeshSelection::All };
            voxelizer.add(g, inputs, &VoxelizeGpuSettings::default())
        }
        // No meshes (a terrain-only scene): the volumes alone.
        None => {
            let (mut color, mut normal) = target;
            voxelizer.add_clear(g, &mut color, &mut normal);
            VoxelizeGpuOutputs { color, normal }
        }
    };
    add_scene_volumes(g, passes, &mapping, volumes, &mut out.color, &mut out.normal);
    out
}

/// Adds the clipmap's passes for this frame (see the module comment).
pub fn add_passes<'a>(g: &mut Graph<'a>, p: &'a VoxelPasses, c: GiClipInput<'a>, i: &GiPassInputs<'a, '_>) -> Option<GiTrace> {
    let GiPassInputs { frame, lights, eye, settings: s, ao_radius, shadow_map, volumes } = *i;
    let (voxelizer, passes) = (p.voxelize_gpu.as_ref()?, p.gi.as_ref()?);
    let cm = c.clipmap;
    let res = cm.resolution;
    // The levels' radiance stacked along z (level l from z = l * res), so that the trace reads
    // every level through one sampler; mips down to 1³ a level, which never mix two levels.
    let desc = ImageDesc::d3(RADIANCE_FORMAT, [res, res, res * cm.levels.len() as u32]).mips(cm.mips());
    let (mut radiance, fresh) = g.persistent("gi.clip", desc);
    let mut scratch: Option<(Handle<Image>, Handle<Image>)> = None;
    let mut injected = false;
    for (l, level) in cm.levels.iter().enumerate() {
        let update = c.frame.updates.iter().find(|(k, _)| *k == l).map(|&(_, u)| u);
        if update.is_some() || c.frame.inject_all || fresh {
            let mapping = cm.mapping(l, eye);
            let name = |v: usize| format!("gi.clip{l}.{}", ["a", "b"][v]);
            let now = level.current_index();
            let (color, normal) = match update {
                None => level.current().import_written(g, &name(now)),
                Some(update) => {
                    let target = level.current().import_discard(g, &name(now));
                    let out = match (update, level.corner) {
                        (LevelUpdate::Scroll { shift }, Some(corner)) => {
                            let (copy, slabs) = scroll_regions(res, shift)?;
                            let before = level.previous().import_written(g, &name(1 - now));
                            let mut out = voxelizer.add_copy(g, (&before.0, &before.1), target, vec![copy]);
                            for b in slabs {
                                let into = scratch.take().unwrap_or_else(|| cm.scratch.import_discard(g, "gi.clip.scratch"));
                                let slab = voxelize(g, voxelizer, passes, cm, cm.mapping_at(l, corner, b.offset, b.extent), into, volumes);
                                out = voxelizer.add_copy(g, (&slab.color, &slab.normal), (out.color, out.normal), vec![([0; 3], b.offset.map(|o| o as i32), b.extent)]);
                                scratch = Some((slab.color, slab.normal));
                            }
                            out
                        }
                        _ => voxelize(g, voxelizer, passes, cm, mapping, target, volumes),
                    };
                    // Both stay readable (GENERAL) for the next injection and the next scroll.
                    g.export(&out.color, Access::StorageRead);
                    g.export(&out.normal, Access::StorageRead);
                    (out.color, out.normal)
                }
            };
            let mut push = inject_push(&mapping, eye, lights, 0.0);
            push.pad[1] = (l as u32 * res) as f32;
            let inputs = GiInjectInputs { frame, color: &color, normal: &normal, emission: None, shadow_map: shadow_map.filter(|_| s.shadow_map), keep: true, push };
            passes.add_inject(g, inputs, &mut radiance);
            injected = true;
        }
    }
    if injected {
        passes.add_mips(g, &mut radiance, s.opacity_max, PassId::GiMip);
    }
    let m0 = cm.mapping(0, eye);
    let reach = (res as f32) * (1u32 << (cm.levels.len() - 1)) as f32;
    let mut push = trace_push(&m0, cm.mips(), reach, eye, s, ao_radius);
    push.pad[3] = cm.levels.len() as f32;
    Some(GiTrace { radiance, aniso: None, push })
}

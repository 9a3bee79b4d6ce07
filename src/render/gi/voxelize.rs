//! The GI volume's voxelization: the whole scene once, and after that, when instances move,
//! only the moved ones. An instance that has moved is "dynamic" from then on; the others'
//! voxels are kept in a static volume (voxelized again only when an instance joins the dynamic
//! set), copied under the dynamic instances each time something moves. So dragging one object
//! voxelizes its triangles, not the scene's.
#![deny(unsafe_code)]
use super::GiVolume;
use crate::graph::{Graph, Handle, Image};
use crate::render::passes::voxelize_gpu::{MeshSelection, VoxelizeContent, VoxelizeGpuInputs, VoxelizeGpuOutputs, VoxelizeGpuPass, VoxelizeGpuSettings};
use crate::render::passes::gi_inject::GiPasses;
use crate::render::passes::gi_volume_voxels::{GiVolumeVoxelsInputs, GiVolumeVoxelsPush};
use crate::render::volume_gpu::VolumeGpu;
use crate::render::voxel_volume::VoxelVolume;
use crate::scene::Scene;
use crate::vk::{Access, GfxResult, Gpu};
use crate::voxel::voxelize::GridMapping;
use glam::DMat4;

/// What a GI frame voxelizes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GiVoxelize {
    /// Every instance, into a cleared volume.
    Whole,
    /// The static voxels (voxelized again first when `static_again`) copied into the volume,
    /// then the dynamic instances added.
    Dynamic { static_again: bool },
}

/// The world matrix of each instance the voxelizer draws, in its mesh order
/// (`voxel::input::from_scene`).
pub fn instance_worlds(scene: &Scene) -> Vec<DMat4> {
    scene.instances().iter().filter(|i| scene.meshes.get(i.mesh).is_some()).map(|i| i.world).collect()
}

impl GiVolume {
    /// After the scene's instances changed (`worlds` now, `same_meshes`: the geometry only
    /// moved): which instances are dynamic and what the next frame voxelizes.
    pub fn plan_moves(&mut self, gpu: &Gpu, worlds: Vec<DMat4>, same_meshes: bool) -> GfxResult<()> {
        if !same_meshes || worlds.len() != self.worlds.len() {
            self.dynamic = vec![false; worlds.len()];
            self.plan = GiVoxelize::Whole;
        } else {
            let mut joined = false;
            for ((d, now), before) in self.dynamic.iter_mut().zip(&worlds).zip(&self.worlds) {
                if now != before && !*d {
                    *d = true;
                    joined = true;
                }
            }
            self.plan = if self.dynamic.iter().any(|&d| d) {
                if self.static_volume.is_none() {
                    self.static_volume = Some(VoxelVolume::new(gpu, "gi.static", self.mapping.dims)?);
                    joined = true;
                }
                GiVoxelize::Dynamic { static_again: joined }
            } else {
                GiVoxelize::Whole
            };
        }
        self.worlds = worlds;
        self.voxelized = false;
        Ok(())
    }
}

/// A scene volume the GI voxelization takes: its pass index, placement and imported image.
pub struct GiSceneVolume<'a> {
    pub index: u16,
    pub volume: &'a VolumeGpu,
    pub image: Handle<Image>,
}

/// Adds the passes of `plan` and returns the packed colour and normal volumes and the emission
/// volume (re-voxelized with any voxelization: only the emitters draw); None: imported as left.
/// `volumes` are added after the meshes (`passes::gi_volume_voxels`) whenever anything is voxelized.
pub fn add_voxelization<'a>(g: &mut Graph<'a>, voxelizer: &'a VoxelizeGpuPass, passes: &'a GiPasses, v: &'a GiVolume, plan: Option<GiVoxelize>, volumes: &[GiSceneVolume<'a>]) -> (Handle<Image>, Handle<Image>, Option<Handle<Image>>) {
    let settings = VoxelizeGpuSettings::default();
    let export = |g: &mut Graph<'a>, out: &VoxelizeGpuOutputs| {
        g.export(&out.color, Access::StorageRead);
        g.export(&out.normal, Access::StorageRead);
    };
    let run = |g: &mut Graph<'a>, (color, normal): (Handle<Image>, Handle<Image>), content, clear, meshes| voxelizer.add(g, VoxelizeGpuInputs { geometry: &v.geometry, content, mapping: v.mapping, color, normal, clear, meshes }, &settings);
    let emission = v.emission.as_ref().map(|e| match plan {
        Some(_) => {
            let target = e.import_discard(g, "gi.emission");
            let out = run(g, target, VoxelizeContent::Emission, true, MeshSelection::All);
            export(g, &out);
            out.color
        }
        None => e.import_written(g, "gi.emission").0,
    });
    let albedo = VoxelizeContent::Albedo;
    let out = match (plan, v.static_volume.as_ref()) {
        (None, _) => {
            let (c, n) = v.volume.import_written(g, "gi.voxels");
            VoxelizeGpuOutputs { color: c, normal: n }
        }
        (Some(GiVoxelize::Dynamic { static_again }), Some(sv)) => {
            let base = if static_again {
                let target = sv.import_discard(g, "gi.static");
                run(g, target, albedo, true, MeshSelection::Where(&v.dynamic, false))
            } else {
                let (c, n) = sv.import_written(g, "gi.static");
                VoxelizeGpuOutputs { color: c, normal: n }
            };
            let target = v.volume.import_discard(g, "gi.voxels");
            let copied = voxelizer.add_copy(g, (&base.color, &base.normal), target, vec![([0; 3], [0; 3], v.mapping.dims)]);
            // The static volume stays readable (GENERAL) for the next copy.
            export(g, &base);
            run(g, (copied.color, copied.normal), albedo, false, MeshSelection::Where(&v.dynamic, true))
        }
        (Some(_), _) => {
            let target = v.volume.import_discard(g, "gi.voxels");
            run(g, target, albedo, true, MeshSelection::All)
        }
    };
    let (mut color, mut normal) = (out.color, out.normal);
    if plan.is_some() {
        add_scene_volumes(g, passes, &v.mapping, volumes, &mut color, &mut normal);
        export(g, &VoxelizeGpuOutputs { color: color.clone(), normal: normal.clone() });
    }
    (color, normal, emission)
}

/// Adds `volumes` to the packed `color` and `normal` volumes of the grid `mapping`
/// (`passes::gi_volume_voxels`, after the meshes).
pub fn add_scene_volumes<'a>(g: &mut Graph<'a>, passes: &'a GiPasses, mapping: &GridMapping, volumes: &[GiSceneVolume<'a>], color: &mut Handle<Image>, normal: &mut Handle<Image>) {
    for sv in volumes {
        let push = GiVolumeVoxelsPush::new(mapping, sv.volume.origin, sv.volume.voxel_size, sv.volume.rotation);
        passes.volume_voxels.add(g, GiVolumeVoxelsInputs { volume: &sv.image, push, index: sv.index }, color, normal);
    }
}

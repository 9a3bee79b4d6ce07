//! Drawing into the static shadow map (`frame::build_frame` wires it): the meshes, the solid
//! voxel volumes, the point clouds and the streamed terrain's slots, whole or as one slice of a
//! time-sliced rebuild (`shadow_rebuild::MapDraw`).
#![deny(unsafe_code)]
use super::frame::{Passes, VoxelPasses};
use super::passes::point_shadow::PointShadowInputs;
use super::passes::shadow::ShadowInputs;
use super::passes::voxel_shadow::VoxelShadowInputs;
use super::scene_gpu::SceneGpu;
use super::volume_gpu::{VolumeGpu, VolumeHandles};
use crate::graph::{Graph, Handle, Image};
use crate::settings::RenderSettings;

/// What drawing into a shadow map needs of the frame.
pub struct ShadowDrawCtx<'a, 'f> {
    pub p: &'a Passes,
    pub vp: Option<&'a VoxelPasses>,
    pub scene: &'a SceneGpu,
    pub frame: &'a super::shadow_setup::ShadowFrame,
    pub instances: &'a crate::vk::Buffer,
    /// The voxel volumes drawn as first hit and as cubes (indices into `all`).
    pub march: &'f [usize],
    pub cubes: &'f [usize],
    pub all: &'f [&'a VolumeGpu],
    pub handles: &'f [VolumeHandles],
    pub tf: &'f super::volume_tf::TfParams,
    pub s: &'a RenderSettings,
    /// The streamed window volume (index into `all`): `MapDraw::slots` are its face-list blocks.
    pub terrain_volume: Option<usize>,
}

impl<'a> ShadowDrawCtx<'a, '_> {
    /// Draws `d` into `map`: with `first`, cleared, the meshes, the solid voxels (first hit or
    /// cubes; not accumulated ones, not bricked ones: they have no face lists) and the point
    /// clouds (drawn with the meshes: not when the mesh pass is off), all with the frame's own
    /// setup; then the slots `d.slots` of the streamed terrain (the meshed terrain's chunk
    /// slots, or the window volume's face-list blocks) with `d`'s cells and origin.
    pub fn draw(&self, g: &mut Graph<'a>, map: &mut Handle<Image>, terrain_mesh: Option<&mut (&'a super::terrain_mesh::TerrainMesh, super::terrain_mesh::TerrainMeshHandles)>, d: &super::shadow_rebuild::MapDraw) {
        let (frame, s, side) = (self.frame, self.s, self.frame.map_size.1);
        if d.first {
            self.p.shadow.add(g, ShadowInputs { scene: self.scene, frame, instances: self.instances }, map, &s.shadow);
        }
        let voxel_shadow = self.vp.and_then(|v| v.voxel_shadow.as_ref());
        for (k, &vi) in self.march.iter().chain(self.cubes).filter(|&&vi| self.all[vi].stream.is_none()).enumerate() {
            let terrain = Some(vi) == self.terrain_volume;
            if !d.first && !terrain {
                continue;
            }
            let mut push = self.all[vi].raster_push(d.origin, &s.voxel, self.tf);
            push.voxel_size[3] = 1.0;
            let blocks = d.slots.clone().filter(|_| terrain).map(|r| r.collect());
            let inputs = VoxelShadowInputs { map, cells: d.cells.clone(), side, index: k, handles: &self.handles[vi], volume: self.all[vi], blocks, push };
            if let Some(vs) = voxel_shadow {
                vs.add(g, inputs, &s.shadow);
            }
        }
        if d.first {
            if let Some(pp) = self.p.points.as_ref() {
                for (k, cloud) in self.scene.point_clouds.iter().filter(|c| c.casts_shadow && s.gbuffer.enabled).enumerate() {
                    let inputs = PointShadowInputs { map, cells: &frame.cells, side, index: k, cloud, shadow_origin: frame.origin };
                    pp.point_shadow.add(g, inputs, &s.shadow);
                }
            }
        }
        if let (Some((tm, h)), Some(vp)) = (terrain_mesh, self.vp) {
            let slots = d.slots.clone().unwrap_or(0..tm.slots());
            add_terrain_shadow(g, vp, tm, h, map, d, side, slots, &s.shadow);
        }
    }
}

/// The meshed terrain's chunk slots `slots` into the shadow map with `d`'s cells and origin:
/// a second cull dispatch (the union of the cells' side planes, faces turned away from the sun
/// skipped) writes those arguments.
#[allow(clippy::too_many_arguments)]
fn add_terrain_shadow<'a>(
    g: &mut Graph<'a>,
    vp: &'a VoxelPasses,
    tm: &'a super::terrain_mesh::TerrainMesh,
    h: &mut super::terrain_mesh::TerrainMeshHandles,
    map: &mut Handle<Image>,
    d: &super::shadow_rebuild::MapDraw,
    side: u32,
    slots: std::ops::Range<u32>,
    s: &crate::settings::ShadowSettings,
) {
    use super::passes::terrain_cull::TerrainCullInputs;
    use super::passes::terrain_shadow::TerrainShadowInputs;
    let n = tm.slots();
    let origin = tm.source.terrain_point(d.origin);
    let push = super::passes::terrain_cull::shadow_cull_push(&d.cells, origin, tm.source.voxel_size, tm.source.chunk_size(), n);
    vp.terrain_cull.add(g, TerrainCullInputs { table: &h.table, indirect: &mut h.indirect_all, slots: n, push });
    let inputs = TerrainShadowInputs { map, cells: d.cells.clone(), side, quads: &h.quads, table: &h.table, indirect: &h.indirect_all, slots, origin, voxel_size: tm.source.voxel_size };
    vp.terrain_shadow.add(g, inputs, s);
}

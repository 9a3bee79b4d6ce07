//! A scene's solid colour volume added to the GI voxelization (`shaders/gi_volume_voxels.comp`):
//! per GI voxel, the volume's voxel at its centre, surface voxels with their colour and outward
//! normal, inner ones black and without a normal (opaque, nothing to inject), through the
//! voxelizer's running average, so voxels and meshes light each other through the cones.
#![deny(unsafe_code)]
use crate::graph::{Graph, Handle, Image, PassId};
use crate::render::volume_gpu::VolumeGpu;
use crate::shaders::gen::gi_volume_voxels_comp as sh;
use crate::shaders::ShaderLibrary;
use crate::vk::{GfxResult, Gpu, PassKind, Pipeline, SamplerInfo};
use crate::voxel::voxelize::GridMapping;
use glam::{DMat4, DVec3};

/// Push constants of `gi_volume_voxels.comp` (80 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GiVolumeVoxelsPush {
    /// GI voxel coordinates to the volume's texel coordinates.
    pub to_volume: [[f32; 4]; 4],
    /// xyz: the GI grid's voxels.
    pub dims: [u32; 4],
}

impl GiVolumeVoxelsPush {
    /// The GI grid `gi` against a volume placed at `origin` (its texel (0,0,0) corner), voxels
    /// `voxel_size`, axes `rotation` (world = origin + rotation (texel x voxel_size)).
    pub fn new(gi: &GridMapping, origin: DVec3, voxel_size: DVec3, rotation: glam::DMat3) -> Self {
        let gi_origin = DVec3::from(gi.origin.map(f64::from));
        let gi_size = DVec3::from(gi.voxel_size.map(f64::from));
        let m = DMat4::from_scale(voxel_size.recip()) * DMat4::from_mat3(rotation.inverse()) * DMat4::from_translation(gi_origin - origin) * DMat4::from_scale(gi_size);
        Self { to_volume: m.as_mat4().to_cols_array_2d(), dims: [gi.dims[0], gi.dims[1], gi.dims[2], 0] }
    }
}

pub struct GiVolumeVoxelsPass {
    pipeline: Pipeline,
}

pub struct GiVolumeVoxelsInputs<'h> {
    /// The volume's RGBA8 colour image (alpha: solid).
    pub volume: &'h Handle<Image>,
    pub push: GiVolumeVoxelsPush,
    /// Which volume (the pass's index).
    pub index: u16,
}

/// Whether a volume can go into the GI voxelization: a colour volume held whole (not scalar,
/// not streamed in bricks).
pub fn takes(v: &VolumeGpu) -> bool {
    !v.scalar && v.stream.is_none()
}

impl GiVolumeVoxelsPass {
    pub fn new(gpu: &Gpu, shaders: &ShaderLibrary) -> GfxResult<Self> {
        Ok(Self { pipeline: Pipeline::compute(gpu, "gi_volume_voxels", &shaders.get(sh::FILE)?)? })
    }

    /// Adds the volume to the packed `color` and `normal` volumes (written before this pass).
    pub fn add<'a>(&'a self, g: &mut Graph<'a>, i: GiVolumeVoxelsInputs<'_>, color: &mut Handle<Image>, normal: &mut Handle<Image>) {
        let push = i.push;
        let d = push.dims;
        let p = &self.pipeline;
        g.pass(PassId::GiVolumeVoxels(i.index), PassKind::Compute)
            .sampled_with(sh::VOLUME_TEX, i.volume, SamplerInfo::NEAREST_CLAMP)
            .storage_rw(sh::COLOR_VOLUME, color)
            .storage_rw(sh::NORMAL_VOLUME, normal)
            .record(move |ctx| {
                ctx.bind(p)?;
                ctx.rec.push_constants(p, bytemuck::bytes_of(&push))?;
                ctx.rec.dispatch(d[0].div_ceil(4), d[1].div_ceil(4), d[2].div_ceil(4));
                Ok(())
            });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gi_voxel_centres_map_to_the_volumes_texels() {
        let gi = GridMapping { origin: [-1.0, 0.0, 0.0], voxel_size: [0.5; 3], dims: [8, 8, 8] };
        // A volume at (0, 0, 0) with 0.25 voxels, turned 90 degrees about y (its x along -z).
        let r = glam::DMat3::from_rotation_y(std::f64::consts::FRAC_PI_2);
        let p = GiVolumeVoxelsPush::new(&gi, DVec3::ZERO, DVec3::splat(0.25), r);
        let m = glam::Mat4::from_cols_array_2d(&p.to_volume);
        // GI voxel centre (2.5, 0.5, 0.5) is world (0.25, 0.25, 0.25); in the volume's axes
        // (x = -z, z = x) that is texel (-1, 1, 1).
        let t = m.transform_point3(glam::Vec3::new(2.5, 0.5, 0.5));
        assert!((t - glam::Vec3::new(-1.0, 1.0, 1.0)).length() < 1e-5, "{t}");
        assert_eq!(p.dims, [8, 8, 8, 0]);
    }
}

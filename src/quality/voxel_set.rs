//! The voxel-set metric of the `voxel.resolution` knob: the scene's meshes voxelized by the GPU
//! voxelizer (the pass the frame's GPU voxel source runs, same grid mapping) against the exact
//! CPU voxelizer (`crate::voxel::voxelize`, SAT triangle/box tests) at the same resolution:
//! intersection over union and the false-positive share of the GPU set. Measured once per
//! value, outside any frame (a blocking run with readback: this is a benchmark, not a frame path).
#![deny(unsafe_code)]
use crate::graph::Executor;
use crate::render::passes::voxelize_gpu::{VoxelizeGpuPass, VoxelizeGpuSettings};
use crate::render::voxel_volume::VoxelVolume;
use crate::scene::Scene;
use crate::shaders::ShaderLibrary;
use crate::voxel::storage::VoxelRead;
use crate::voxel::voxelize::{voxelize, Resolution, VoxelizeOptions};
use crate::vk::Gpu;
use anyhow::{anyhow, Context};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VoxelSetAgreement {
    pub cpu: usize,
    pub gpu: usize,
    pub both: usize,
}

impl VoxelSetAgreement {
    /// |CPU ∩ GPU| / |CPU ∪ GPU| (1 for identical sets).
    pub fn iou(&self) -> f64 {
        let union = self.cpu + self.gpu - self.both;
        if union == 0 {
            1.0
        } else {
            self.both as f64 / union as f64
        }
    }

    /// Share of the GPU set that the exact set does not hold.
    pub fn false_positive_rate(&self) -> f64 {
        if self.gpu == 0 {
            0.0
        } else {
            (self.gpu - self.both) as f64 / self.gpu as f64
        }
    }

    /// Share of the exact set that the GPU set misses.
    pub fn false_negative_rate(&self) -> f64 {
        if self.cpu == 0 {
            0.0
        } else {
            (self.cpu - self.both) as f64 / self.cpu as f64
        }
    }
}

/// Voxelizes `scene`'s meshes at `resolution` on the GPU and on the CPU and compares the sets.
pub fn agreement(gpu: &Gpu, scene: &Scene, resolution: u32) -> anyhow::Result<VoxelSetAgreement> {
    let inputs = crate::voxel::input::from_scene(scene);
    if inputs.is_empty() {
        return Err(anyhow!("voxel.resolution: the scene has no meshes to voxelize"));
    }
    let pass = VoxelizeGpuPass::new(gpu, &ShaderLibrary::builtin()?)?;
    let mut exec = Executor::new(gpu, 1)?;
    let geometry = pass.upload(gpu, &inputs)?;
    let cpu = voxelize(&inputs, &VoxelizeOptions { resolution: Resolution::Cube(resolution), ..Default::default() }).map_err(|e| anyhow!("CPU voxelizer: {e}"))?;
    let volume = VoxelVolume::new(gpu, "quality.voxels", cpu.mapping.dims)?;
    let settings = VoxelizeGpuSettings { resolution, ..Default::default() };
    let run = pass.run_blocking(gpu, &mut exec, &geometry, &volume, cpu.mapping, &settings, true)?;
    let rb = run.readback.context("voxelizer readback")?;
    let mut both = 0;
    cpu.voxels.for_each_occupied(&mut |p, _| {
        if rb.occupied(p) {
            both += 1;
        }
    });
    Ok(VoxelSetAgreement { cpu: cpu.voxels.count(), gpu: rb.count(), both })
}

#[cfg(test)]
mod tests {
    use super::VoxelSetAgreement;

    #[test]
    fn iou_and_rates_of_known_sets() {
        let a = VoxelSetAgreement { cpu: 100, gpu: 110, both: 100 };
        assert!((a.iou() - 100.0 / 110.0).abs() < 1e-12);
        assert!((a.false_positive_rate() - 10.0 / 110.0).abs() < 1e-12);
        assert_eq!(a.false_negative_rate(), 0.0);
        let b = VoxelSetAgreement { cpu: 10, gpu: 10, both: 5 };
        assert!((b.iou() - 5.0 / 15.0).abs() < 1e-12);
        assert_eq!(VoxelSetAgreement { cpu: 0, gpu: 0, both: 0 }.iou(), 1.0);
    }
}

//! The transfer function of scalar volumes on the GPU: the 1D table (TF_TABLE_SIZE x 1
//! RGBA16F, sampled by volume_accum; 16-bit floats are filterable on every device, 32-bit ones
//! are not) and, when the settings ask for it, the pre-integrated 2D table (PREINT_SIZE² RGBA16F, for the accumulate step and opacity it was built for), plus the
//! per-frame values the voxel passes take from the CPU table (window, transparent threshold,
//! iso-surface albedo). Rebuilt only when what they depend on changes; a replaced image goes to
//! the deletion queue (frames in flight keep reading the old one).
#![deny(unsafe_code)]
use crate::scene::transfer::preintegrate::{preintegrate, PREINT_SIZE};
use crate::scene::transfer::{TfTable, TransferFunction, Window, TF_TABLE_SIZE};
use crate::settings::{ScalarMode, VoxelRenderSettings};
use crate::vk::{raw as vk, GfxResult, Gpu, Image, ImageInfo};

pub const TF_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;

/// What the voxel passes' push constants take from the transfer function this frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TfParams {
    /// Data values at the TF's ends (the window).
    pub window: (f32, f32),
    /// Data value below which everything is transparent (-1: none), for the current mode.
    pub empty_below: f32,
    /// Iso surfaces' / cubes' albedo (0..1): the TF colour at the iso value.
    pub iso_albedo: [f32; 3],
}

/// The transfer function the settings describe: the file's when one is set, else a colour
/// map or the legacy two-colour preset, each with the settings' opacity ramp.
pub fn effective_tf(s: &VoxelRenderSettings, file: Option<&TransferFunction>) -> TransferFunction {
    match (file, s.colormap) {
        (Some(f), _) => f.clone(),
        (None, Some(m)) => TransferFunction::colormap(m, s.ramp_start, s.ramp_end),
        (None, None) => {
            let (lo, hi) = s.transfer.colors();
            TransferFunction::ramp(lo, hi, s.ramp_start, s.ramp_end)
        }
    }
}

/// The window of `tf` under the settings (their window, else the TF's range).
pub fn effective_window(s: &VoxelRenderSettings, tf: &TransferFunction) -> Window {
    s.window.unwrap_or_else(|| tf.window())
}

pub struct VolumeTf {
    pub table_image: Image,
    pub preint_image: Option<Image>,
    pub table: TfTable,
    pub window: Window,
    pub params: TfParams,
    /// (the TF, its generation) the table was built from.
    built: (TransferFunction, u64),
    /// (step, opacity scale) the pre-integrated table was built for.
    preint_for: Option<(u32, u32)>,
}

impl VolumeTf {
    pub fn new(gpu: &Gpu, s: &VoxelRenderSettings, file: Option<&TransferFunction>, generation: u64) -> GfxResult<Self> {
        let tf = effective_tf(s, file);
        let table = TfTable::from_tf(&tf);
        let table_image = upload(gpu, "volume.tf", TF_TABLE_SIZE as u32, 1, &half_texels(&table.entries))?;
        let window = effective_window(s, &tf);
        let mut me = Self { table_image, preint_image: None, params: params(&table, window, s), table, window, built: (tf, generation), preint_for: None };
        me.update(gpu, s, file, generation)?;
        Ok(me)
    }

    /// Follows the settings (and the file, whose `generation` changes with it).
    pub fn update(&mut self, gpu: &Gpu, s: &VoxelRenderSettings, file: Option<&TransferFunction>, generation: u64) -> GfxResult<()> {
        let tf = effective_tf(s, file);
        if self.built.0 != tf || self.built.1 != generation {
            self.table = TfTable::from_tf(&tf);
            self.table_image = upload(gpu, "volume.tf", TF_TABLE_SIZE as u32, 1, &half_texels(&self.table.entries))?;
            self.built = (tf.clone(), generation);
            self.preint_for = None;
        }
        self.window = effective_window(s, &tf);
        self.params = params(&self.table, self.window, s);
        let wanted = (s.preintegrated && s.scalar == ScalarMode::Accumulate).then_some((s.step_size.max(1e-3).to_bits(), s.max_opacity.to_bits()));
        if wanted.is_some() && wanted != self.preint_for {
            let texels = preintegrate(&self.table, s.step_size.max(1e-3), s.max_opacity);
            self.preint_image = Some(upload(gpu, "volume.tf.preintegrated", PREINT_SIZE as u32, PREINT_SIZE as u32, &half_texels(&texels))?);
            self.preint_for = wanted;
        }
        Ok(())
    }
}

fn params(table: &TfTable, window: Window, s: &VoxelRenderSettings) -> TfParams {
    let empty_below = match s.scalar {
        // Every sample counts towards the minimum and the mean.
        ScalarMode::MinIp | ScalarMode::Average => -1.0,
        _ => table.empty_below(window),
    };
    TfParams { window: window.bounds(), empty_below, iso_albedo: table.albedo_at(s.iso, window) }
}

fn upload(gpu: &Gpu, name: &str, w: u32, h: u32, bytes: &[u8]) -> GfxResult<Image> {
    gpu.upload_image(name, ImageInfo::d2(TF_FORMAT, w, h, vk::ImageUsageFlags::empty()), bytes)
}

/// RGBA f32 entries as RGBA16F texel bytes.
fn half_texels(entries: &[[f32; 4]]) -> Vec<u8> {
    let bits: Vec<u16> = entries.iter().flatten().map(|&x| half::f16::from_f32(x).to_bits()).collect();
    bytemuck::cast_slice(&bits).to_vec()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::transfer::Colormap;

    #[test]
    fn file_over_colormap_over_preset_and_the_window_follows_the_settings() {
        let preset = VoxelRenderSettings::default();
        let (lo, hi) = preset.transfer.colors();
        assert_eq!(effective_tf(&preset, None), TransferFunction::ramp(lo, hi, preset.ramp_start, preset.ramp_end));
        let mapped = VoxelRenderSettings { colormap: Some(Colormap::Magma), ..preset };
        let tf = effective_tf(&mapped, None);
        assert_eq!(tf.colors, Colormap::Magma.color_points(0.0, 1.0));
        let file = TransferFunction::ramp([1.0; 3], [0.0; 3], 0.3, 0.4);
        assert_eq!(effective_tf(&mapped, Some(&file)), file);
        let file = TransferFunction { range: (0.2, 0.6), ..file };
        let (lo, hi) = effective_window(&mapped, &file).bounds();
        assert!((lo - 0.2).abs() < 1e-6 && (hi - 0.6).abs() < 1e-6, "{lo} {hi}");
        let w = Window { width: 0.1, level: 0.5 };
        assert_eq!(effective_window(&VoxelRenderSettings { window: Some(w), ..mapped }, &file), w);
        // MinIP and the mean skip nothing; composite skips below the ramp start.
        let t = TfTable::from_tf(&effective_tf(&preset, None));
        assert_eq!(params(&t, Window::from_range(0.0, 1.0), &VoxelRenderSettings { scalar: ScalarMode::MinIp, ..preset }).empty_below, -1.0);
        let e = params(&t, Window::from_range(0.0, 1.0), &preset).empty_below;
        assert!(e > 0.0 && e <= preset.ramp_start, "{e}");
    }
}

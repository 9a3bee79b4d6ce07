//! The quality knobs `voxen bench quality` sweeps: for each, its values, how a value is applied
//! to `RenderSettings`, the passes whose GPU time it affects, the effect-specific error metric,
//! and the value each quality preset uses.
#![deny(unsafe_code)]
use crate::settings::{GiMode, LightCulling, Quality, RenderSettings};

/// The effect's own error metric, next to FLIP.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EffectMetric {
    None,
    /// RMSE of the AO term against the reference's ray-traced AO.
    AoRmse,
    /// Fraction of (shadow-light facing) pixels whose shadow state differs from ray-traced visibility.
    ShadowMismatch,
    /// 1 - IoU of the GPU voxelizer's set against the exact CPU voxelizer's at the same resolution.
    VoxelIouError,
    /// Mean absolute error of the indirect light (the `gi` xray, linear luminance) against the
    /// reference's one-bounce diffuse image, over the reference's mean; FLIP of such rows is
    /// against the reference's final image plus its indirect light.
    IndirectError,
    /// The ray march's first-hit depth against the reference's exact DDA first hit, in voxels
    /// (`quality::first_hit`): csv effect value = the capped error over covered pixels (a
    /// one-sided hit counts `CAP_VOXELS`), plus mean / p95 over both-hit pixels and the
    /// silhouette mismatch in their own columns.
    FirstHitVoxels,
}

impl EffectMetric {
    /// Whether the Pareto front and the plots rank values by this metric (else by FLIP mean).
    /// The voxel-set IoU measures the GPU voxelizer against the exact one at the *same*
    /// resolution (a correctness figure, about 1 at every value); how well a resolution
    /// approximates the meshes is the FLIP of its voxels against the reference image.
    pub fn ranks(self) -> bool {
        !matches!(self, EffectMetric::None | EffectMetric::VoxelIouError)
    }

    pub fn name(self) -> &'static str {
        match self {
            EffectMetric::None => "",
            EffectMetric::AoRmse => "ao_rmse",
            EffectMetric::ShadowMismatch => "shadow_mismatch",
            EffectMetric::VoxelIouError => "voxel_1-iou",
            EffectMetric::IndirectError => "indirect_err",
            EffectMetric::FirstHitVoxels => "depth_err_vox",
        }
    }
}

pub struct Knob {
    pub name: &'static str,
    /// Value labels, in sweep order.
    pub values: &'static [&'static str],
    pub apply: fn(&mut RenderSettings, usize),
    /// Graph pass-name prefixes whose GPU time the knob changes.
    pub passes: &'static [&'static str],
    pub metric: EffectMetric,
    pub doc: &'static str,
}

impl Knob {
    /// Index into `values` of preset `p`'s setting: the value that, applied to the preset,
    /// leaves it unchanged (None: the preset sets the knob differently from every swept value).
    /// Derived from `RenderSettings::preset`, so the plots' preset marks cannot drift from the
    /// presets.
    pub fn preset_value(&self, p: Quality) -> Option<usize> {
        let preset = RenderSettings::preset(p);
        (0..self.values.len()).find(|&i| {
            let mut s = preset;
            (self.apply)(&mut s, i);
            s == preset
        })
    }
}

pub const KNOBS: &[Knob] = &[
    Knob {
        name: "ssao.samples",
        values: &["off", "2", "4", "8", "16", "32"],
        apply: |s, i| {
            s.ssao.enabled = i > 0;
            s.ssao.samples = [16, 2, 4, 8, 16, 32][i];
        },
        passes: &["ssao", "lighting"],
        metric: EffectMetric::AoRmse,
        doc: "SSAO kernel samples (full resolution, blur 2)",
    },
    Knob {
        name: "ssao.blur",
        values: &["0", "1", "2", "3", "4"],
        apply: |s, i| {
            s.ssao.enabled = true;
            s.ssao.blur_radius = i as u32;
        },
        passes: &["ssao"],
        metric: EffectMetric::AoRmse,
        doc: "SSAO blur radius in texels (16 samples)",
    },
    Knob {
        name: "ssao.resolution",
        values: &["full", "half"],
        apply: |s, i| {
            s.ssao.enabled = true;
            s.ssao.half_resolution = i == 1;
        },
        passes: &["ssao", "lighting"],
        metric: EffectMetric::AoRmse,
        doc: "SSAO at full or half resolution (16 samples, blur 2)",
    },
    Knob {
        name: "shadow.resolution",
        values: &["256", "512", "1024", "2048", "4096"],
        apply: |s, i| s.shadow.resolution = [256, 512, 1024, 2048, 4096][i],
        passes: &["shadow", "lighting"],
        metric: EffectMetric::ShadowMismatch,
        doc: "static sun shadow map side in texels (3x3 PCF; re-rendered every frame to time it)",
    },
    Knob {
        name: "shadow.pcf",
        values: &["1x1", "3x3", "5x5", "7x7", "9x9"],
        apply: |s, i| s.shadow.pcf_radius = i as u32,
        passes: &["lighting"],
        metric: EffectMetric::ShadowMismatch,
        doc: "PCF kernel (2048 map)",
    },
    Knob {
        name: "shadow.cascades",
        values: &["static", "1", "2", "3", "4"],
        apply: |s, i| {
            s.cascades.enabled = i > 0;
            s.cascades.count = i.max(1) as u32;
        },
        passes: &["shadow", "lighting"],
        metric: EffectMetric::ShadowMismatch,
        doc: "static map or 1-4 cascades of 1024 texels",
    },
    Knob {
        name: "fxaa",
        values: &["off", "on"],
        apply: |s, i| s.fxaa.enabled = i == 1,
        passes: &["fxaa"],
        metric: EffectMetric::None,
        doc: "FXAA (against the 1-sample-per-pixel aliasing of the supersampled reference)",
    },
    Knob {
        name: "aa.mode",
        values: &["off", "fxaa", "taa"],
        apply: |s, i| s.set_aa_mode([crate::settings::AaMode::Off, crate::settings::AaMode::Fxaa, crate::settings::AaMode::Taa][i]),
        passes: &["fxaa", "taa"],
        metric: EffectMetric::None,
        doc: "anti-aliasing: none, FXAA or TAA (Halton jitter + history; converges over the measured frames)",
    },
    Knob {
        name: "ibl",
        values: &["off", "on"],
        apply: |s, i| s.ibl.enabled = i == 1,
        passes: &["ibl", "lighting"],
        metric: EffectMetric::None,
        doc: "image-based lighting from the sky (environment maps re-made every frame to time the precompute)",
    },
    Knob {
        name: "bloom.passes",
        values: &["off", "2", "4", "6"],
        apply: |s, i| {
            s.bloom.enabled = i > 0;
            s.bloom.passes = [4, 2, 4, 6][i];
        },
        passes: &["bloom", "tonemap"],
        metric: EffectMetric::None,
        doc: "bloom blur passes (an artistic effect: the reference has no bloom, so it only adds error)",
    },
    Knob {
        name: "light_culling",
        values: &["off", "tiled"],
        apply: |s, i| s.light_culling.mode = if i == 1 { LightCulling::Tiled } else { LightCulling::Off },
        passes: &["light_cull", "lighting"],
        metric: EffectMetric::None,
        doc: "every light per pixel or tiled light lists (exact: the error must not change)",
    },
    Knob {
        name: "parallax.steps",
        values: &["off", "4", "8", "16", "32", "64"],
        apply: |s, i| {
            s.parallax.enabled = i > 0;
            let n = [32, 4, 8, 16, 32, 64][i];
            (s.parallax.max_steps, s.parallax.min_steps) = (n, (n / 4).max(1));
        },
        passes: &["gbuffer"],
        metric: EffectMetric::None,
        doc: "parallax occlusion mapping layers at grazing view (a quarter of them at normal incidence; 4 refinement steps) against the reference's exact height-field hit (materials with a height map: the demo floor)",
    },
    Knob {
        name: "voxel.steps",
        values: &["8", "16", "32", "64", "512"],
        apply: |s, i| s.voxel.max_steps = [8, 16, 32, 64, 512][i],
        passes: &["volume_march"],
        metric: EffectMetric::FirstHitVoxels,
        doc: "ray-march iterations per pixel (voxel, brick or coarse-cell steps) against the exact CPU DDA first hit of the reference (first-hit depth error in voxels and silhouette mismatch from the read-back G-buffer depth); only scenes with volumes (.vox, .dat, .nrrd) show it",
    },
    Knob {
        name: "voxel.step",
        values: &["0.25", "0.5", "1", "2", "4"],
        apply: |s, i| s.voxel.step_size = [0.25, 0.5, 1.0, 2.0, 4.0][i],
        passes: &["volume_accum"],
        metric: EffectMetric::FirstHitVoxels,
        doc: "accumulate-mode sample spacing in voxels against the converged emission-absorption integral of the reference (scalar volumes with --voxel-modes accumulate); the first-hit depth metric covers the solid volumes in view (the accumulate pass writes no depth: on an accumulated volume alone it is empty and the knob ranks by FLIP)",
    },
    Knob {
        name: "voxel.resolution",
        values: &["32", "64", "128", "256"],
        apply: |s, i| {
            // The original's real-time mode: the meshes re-voxelized every frame and drawn as
            // voxels only, so the pass time is the voxelizer's and FLIP is voxels vs meshes.
            s.gpu_voxels = crate::settings::GpuVoxelSettings { enabled: true, resolution: [32, 64, 128, 256][i], auto_refresh: true, hide_meshes: true, ..Default::default() };
        },
        passes: &["voxelize_gpu", "voxel_convert", "volume_occupancy", "voxel_faces", "volume_march", "voxel_raster"],
        metric: EffectMetric::VoxelIouError,
        doc: "GPU voxelization of the meshes every frame, drawn voxels-only (1-IoU against the exact CPU voxelizer)",
    },
    Knob {
        name: "gi.mode",
        values: &["off", "vct", "vct2"],
        apply: |s, i| s.gi.mode = [GiMode::Off, GiMode::Vct, GiMode::VctTwoBounces][i],
        passes: &GI_PASSES,
        metric: EffectMetric::IndirectError,
        doc: "voxel cone-traced GI (64^3, 6 cones) with one bounce, with two (against the reference's two-bounce light), or none (the error of 'off' is the whole one-bounce image)",
    },
    Knob {
        name: "gi.cones",
        values: &["1", "5", "6", "9", "16"],
        apply: |s, i| {
            s.gi.mode = GiMode::Vct;
            s.gi.cones = [1, 5, 6, 9, 16][i];
        },
        passes: &GI_PASSES,
        metric: EffectMetric::IndirectError,
        doc: "diffuse cones per pixel (aperture from the count; 64^3)",
    },
    Knob {
        name: "gi.resolution",
        values: &["32", "64", "128"],
        apply: |s, i| {
            s.gi.mode = GiMode::Vct;
            s.gi.resolution = [32, 64, 128][i];
        },
        passes: &GI_PASSES,
        metric: EffectMetric::IndirectError,
        doc: "radiance volume voxels along the scene's longest side (6 cones)",
    },
    Knob {
        name: "gi.mips",
        values: &["isotropic", "anisotropic"],
        apply: |s, i| {
            s.gi.mode = GiMode::Vct;
            s.gi.mips = [crate::settings::GiMips::Isotropic, crate::settings::GiMips::Anisotropic][i];
        },
        passes: &GI_PASSES,
        metric: EffectMetric::IndirectError,
        doc: "radiance mips: one isotropic chain or six directional chains (64^3, 6 cones)",
    },
    Knob {
        name: "gi.layout",
        values: &["bounded", "clipmap"],
        apply: |s, i| {
            s.gi.mode = GiMode::Vct;
            s.gi.layout = crate::settings::GiLayout::ALL[i];
        },
        passes: &GI_PASSES,
        metric: EffectMetric::IndirectError,
        doc: "one volume fitted to the scene (64^3) or 4 camera-centred clipmap levels of 64^3 (finest voxel 0.25), isotropic, 6 cones",
    },
    Knob {
        name: "gi.step",
        values: &["1.0", "0.5", "0.25"],
        apply: |s, i| {
            s.gi.mode = GiMode::Vct;
            s.gi.step = [1.0, 0.5, 0.25][i];
        },
        passes: &GI_PASSES,
        metric: EffectMetric::IndirectError,
        doc: "cone step as a fraction of the cone diameter (64^3, 6 cones)",
    },
    Knob {
        name: "gi.shadow_map",
        values: &["march", "map"],
        apply: |s, i| {
            s.gi.mode = GiMode::Vct;
            s.gi.shadow_map = i == 1;
        },
        passes: &GI_PASSES,
        metric: EffectMetric::IndirectError,
        doc: "the sun's injected light shadowed by a ray march through the voxel occupancy or by its static shadow map (64^3, 6 cones)",
    },
    Knob {
        name: "gi.half_res",
        values: &["off", "on"],
        apply: |s, i| {
            s.gi.mode = GiMode::Vct;
            s.gi.half_res = i == 1;
        },
        passes: &GI_PASSES,
        metric: EffectMetric::IndirectError,
        doc: "cone tracing at full resolution, or one pixel in four with a depth- and normal-aware upsample (64^3, 6 cones)",
    },
    Knob {
        name: "gi.temporal",
        values: &["off", "on"],
        apply: |s, i| {
            s.gi.mode = GiMode::Vct;
            s.gi.temporal = i == 1;
        },
        passes: &GI_PASSES,
        metric: EffectMetric::IndirectError,
        doc: "temporal accumulation of the traced indirect light, the cone set turned per pixel and frame (64^3, 6 cones; the sweep's frames of a still camera)",
    },
];

/// The passes GI adds or changes. Voxelization and injection run only in the first frame of a
/// static scene (before the sweep's warm-up frames end), so a sweep's medians are the per-frame
/// cost of the trace, its accumulation and the upsample in the lighting pass; `voxen bench
/// frame --gi vct` prints the one-off costs.
const GI_PASSES: [&str; 3] = ["voxelize_gpu", "gi", "lighting"];

/// The settings a knob's reference is rendered with, where it differs from the sweep's base:
/// the reference models parallax only when it is on, and the `parallax.steps` values are
/// measured against the height-mapped surface (its "off" value then shows the flat surface's
/// error).
pub fn reference_settings(k: &Knob, base: &RenderSettings) -> Option<RenderSettings> {
    (k.name == "parallax.steps").then(|| {
        let mut s = *base;
        s.parallax.enabled = true;
        s
    })
}

/// Knobs named on the command line (`all` = every knob); an unknown name is an error listing them.
pub fn select(names: &[String]) -> Result<Vec<&'static Knob>, String> {
    if names.is_empty() || names.iter().any(|n| n == "all") {
        return Ok(KNOBS.iter().collect());
    }
    names
        .iter()
        .map(|n| KNOBS.iter().find(|k| k.name == n).ok_or_else(|| format!("unknown knob '{n}'; one of: all, {}", KNOBS.iter().map(|k| k.name).collect::<Vec<_>>().join(", "))))
        .collect()
}

/// Settings every sweep starts from: `base` with the shadow map re-rendered every frame (so its
/// cost is measured, not cached), the IBL maps likewise, and auto exposure off (it adapts over frames).
pub fn sweep_base(base: &RenderSettings) -> RenderSettings {
    let mut s = *base;
    s.shadow.auto_refresh = true;
    s.ibl.auto_refresh = true;
    s.auto_exposure.enabled = false;
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    /// The preset marks come from `RenderSettings::preset` (a preset edited there moves them).
    #[test]
    fn preset_marks_follow_the_presets() {
        let k = |name: &str| KNOBS.iter().find(|k| k.name == name).unwrap();
        let marks = |name: &str| Quality::ALL.map(|p| k(name).preset_value(p));
        assert_eq!(marks("ssao.samples"), [Some(0), Some(3), Some(3), Some(3)]);
        assert_eq!(marks("shadow.pcf"), [Some(0), Some(1), Some(1), Some(1)]);
        assert_eq!(marks("shadow.resolution"), [Some(2), Some(3), Some(3), Some(4)]);
        assert_eq!(marks("bloom.passes"), [Some(0), Some(1), Some(2), Some(3)]);
        assert_eq!(marks("parallax.steps"), [Some(0), Some(2), Some(4), Some(4)]);
        // GI is off in every preset; a GI knob's values all turn it on.
        assert_eq!(marks("gi.cones"), [None; 4]);
        let mut changed = RenderSettings::preset(Quality::Ultra);
        changed.shadow.pcf_radius = 2;
        let mut s = changed;
        (k("shadow.pcf").apply)(&mut s, 2);
        assert_eq!(s, changed, "5x5 applied to a 5x5 preset leaves it unchanged");
    }

    #[test]
    fn every_knob_changes_the_settings_and_presets_index_its_values() {
        for k in KNOBS {
            let base = RenderSettings::default();
            let all: Vec<RenderSettings> = (0..k.values.len())
                .map(|i| {
                    let mut s = base;
                    (k.apply)(&mut s, i);
                    s
                })
                .collect();
            for i in 1..all.len() {
                assert_ne!(all[i - 1], all[i], "{}: values {} and {} give the same settings", k.name, i - 1, i);
            }
            for p in Quality::ALL {
                if let Some(i) = k.preset_value(p) {
                    assert!(i < k.values.len(), "{} {p:?}", k.name);
                }
            }
        }
        assert!(select(&["nope".into()]).is_err());
        assert_eq!(select(&["all".into()]).map(|v| v.len()), Ok(KNOBS.len()));
    }
}

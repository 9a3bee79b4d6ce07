//! `voxen bench quality`: per scene, one reference render (CPU, `crate::reference`) at the
//! bench size, then every value of every selected knob rendered on the GPU with everything
//! else at the base settings, timed (median GPU timestamps per pass) and compared with the
//! reference (FLIP + the knob's own metric); then the four presets as a whole.
#![deny(unsafe_code)]
use super::knobs::{sweep_base, EffectMetric, Knob};
use super::first_hit::{engine_distances, first_hit_error, FirstHitStats};
use super::metrics::{decode_grey, flip, rmse, shadow_mismatch, to_rgb, FlipStats};
use crate::reference::first_hit::FirstHitImage;
use crate::reference::ReferenceImages;
use crate::render::headless::Headless;
use crate::scene::Scene;
use crate::settings::{DebugChannel, Quality, RenderSettings, View};
use crate::vk::Gpu;
use std::path::PathBuf;
use std::time::Instant;

pub struct SweepOptions {
    pub size: (u32, u32),
    pub spp: u32,
    /// Measured frames per value (after 2 warm-up frames).
    pub frames: u32,
    pub base: RenderSettings,
    /// Where the reference and error-map images go (None: not written).
    pub images: Option<PathBuf>,
}

/// One measured configuration.
#[derive(Clone, Debug)]
pub struct Row {
    pub scene: String,
    /// Knob name, or "preset".
    pub knob: String,
    pub value: String,
    /// Presets that use this value (e.g. "medium high").
    pub presets: Vec<Quality>,
    /// Median GPU ms of the knob's passes, and of the whole frame (sum of pass medians).
    pub pass_ms: f64,
    pub frame_ms: f64,
    pub flip: FlipStats,
    pub metric: EffectMetric,
    pub effect: Option<f32>,
    /// `FirstHitVoxels` rows: the first-hit depth statistics (mean / p95 in voxels, mismatch).
    pub first_hit: Option<FirstHitStats>,
}

impl Row {
    /// The error the Pareto front and the plots use: the knob's own metric where it has one
    /// (FLIP mean barely moves with a knob whose effect covers a small part of the frame),
    /// else FLIP mean.
    pub fn error(&self) -> f64 {
        self.effect.filter(|_| self.metric.ranks()).map(|e| e as f64).unwrap_or(self.flip.mean as f64)
    }

    pub fn error_name(&self) -> &'static str {
        if self.effect.is_some() && self.metric.ranks() {
            self.metric.name()
        } else {
            "FLIP mean"
        }
    }
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

/// Renders `frames` timed frames; returns the last image and the per-pass GPU medians.
fn measure(hl: &mut Headless, scene: &Scene, s: &RenderSettings, frames: u32) -> anyhow::Result<(image::RgbaImage, Vec<(String, f64)>)> {
    for _ in 0..2 {
        hl.render(scene, s, 1)?;
    }
    let mut acc: Vec<(String, Vec<f64>)> = Vec::new();
    let mut img = None;
    for _ in 0..frames.max(1) {
        img = Some(hl.render(scene, s, 1)?);
        for (id, ms) in hl.renderer.gpu_timings() {
            // Grouped by the pass's display name: a knob names the passes it affects by prefix.
            let n = id.to_string();
            match acc.iter_mut().find(|(a, _)| *a == n) {
                Some((_, v)) => v.push(*ms),
                None => acc.push((n, vec![*ms])),
            }
        }
    }
    let img = img.ok_or_else(|| anyhow::anyhow!("no frame rendered"))?;
    Ok((img, acc.into_iter().map(|(n, mut v)| (n, median(&mut v))).collect()))
}

fn affected(timings: &[(String, f64)], prefixes: &[&str]) -> f64 {
    timings.iter().filter(|(n, _)| prefixes.iter().any(|p| n == p || n.starts_with(&format!("{p}.")) || n.starts_with(&format!("{p}_")))).map(|(_, ms)| ms).sum::<f64>() + 0.0
}

/// The AO term the frame used: the SSAO (blurred) xray decoded, or 1 without SSAO.
fn engine_ao(hl: &mut Headless, scene: &Scene, s: &RenderSettings) -> anyhow::Result<Vec<f32>> {
    let (w, h) = (hl.extent.width, hl.extent.height);
    if !s.ssao.enabled {
        return Ok(vec![1.0; w as usize * h as usize]);
    }
    let ch = if s.ssao.blur_radius > 0 { DebugChannel::SsaoBlur } else { DebugChannel::Ssao };
    let v = RenderSettings { view: View::Xray(ch), ..*s };
    Ok(decode_grey(&hl.render(scene, &v, 1)?))
}

/// The frame's indirect light: the `gi` xray decoded to linear luminance (tone operator none,
/// exposure 1: the sRGB decode is the HDR value, clipped at 1); zeros with GI off.
fn engine_indirect(hl: &mut Headless, scene: &Scene, s: &RenderSettings) -> anyhow::Result<Vec<f32>> {
    let mut v = RenderSettings { view: View::Xray(DebugChannel::Gi), fxaa: crate::settings::FxaaSettings { enabled: false, ..s.fxaa }, ..*s };
    v.tonemap.operator = crate::settings::ToneOperator::None;
    v.tonemap.exposure = 1.0;
    v.tonemap.gamma = 2.2;
    v.tonemap.lut = false;
    v.bloom.enabled = false;
    let img = hl.render(scene, &v, 1)?;
    let lin = |c: u8| {
        let c = c as f32 / 255.0;
        if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
    };
    Ok(img.pixels().map(|p| 0.2126 * lin(p[0]) + 0.7152 * lin(p[1]) + 0.0722 * lin(p[2])).collect())
}

/// Mean absolute luminance error of `engine` against the reference's indirect light, over the
/// reference's mean (the reference clipped at 1 like the engine's readback).
pub fn indirect_error(engine: &[f32], reference: &[glam::Vec3]) -> f32 {
    let r: Vec<f32> = reference.iter().map(|c| (0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z).clamp(0.0, 1.0)).collect();
    let err: f64 = engine.iter().zip(&r).map(|(a, b)| (a - b).abs() as f64).sum();
    let mean: f64 = r.iter().map(|&x| x as f64).sum();
    (err / mean.max(1e-9)) as f32
}

/// Sweeps `knobs` (and the presets) on `scene` against a reference rendered here.
pub fn sweep_scene(gpu: &Gpu, name: &str, scene: &Scene, knobs: &[&Knob], o: &SweepOptions) -> anyhow::Result<(Vec<Row>, ReferenceImages)> {
    let (w, h) = o.size;
    let t = Instant::now();
    let base = sweep_base(&o.base);
    // With a GI knob the reference traces the second bounce too (for the rows with two).
    let gi_knobs = knobs.iter().any(|k| k.metric == EffectMetric::IndirectError);
    let ref_settings = if gi_knobs { RenderSettings { gi: crate::settings::GiSettings { mode: crate::settings::GiMode::VctTwoBounces, ..base.gi }, ..base } } else { base };
    let reference = crate::reference::render_simple(scene, &ref_settings, o.size, o.spp, 0);
    let ref_img = reference.final_srgb8();
    // What GI rows are compared with: the reference's final image plus its indirect light of
    // as many bounces as the row's GI traces (one with GI off).
    let with_bounces = |n: u32| {
        let hdr: Vec<glam::Vec3> = reference.final_hdr.iter().zip(&reference.indirect_bounces(n)).map(|(a, b)| *a + *b).collect();
        reference.tonemapped(&hdr)
    };
    let ref_gi_img = [with_bounces(1), if gi_knobs { with_bounces(2) } else { ref_img.clone() }];
    println!("{name}: reference {w}x{h} at {} spp in {:.1} s", reference.spp, t.elapsed().as_secs_f64());
    if let Some(dir) = &o.images {
        reference.write(&dir.join(format!("{name}.reference.png")))?;
    }
    let mut hl = Headless::new(gpu, w, h)?;
    hl.renderer.set_scene(scene, &base)?;
    let no_shadow = RenderSettings { shadow: crate::settings::ShadowSettings { enabled: false, ..base.shadow }, ..base };
    let unshadowed = hl.render(scene, &no_shadow, 2)?;
    // The height-mapped reference (parallax on), for the parallax knob and the presets that
    // turn parallax on; rendered only where the scene has a height-mapped material.
    let has_height = scene.materials.iter().any(|m| m.maps.height.is_some() && m.height_scale > 0.0);
    let mut parallax_base = base;
    parallax_base.parallax.enabled = true;
    let ref_parallax = if has_height {
        let t = Instant::now();
        let r = crate::reference::render_simple(scene, &parallax_base, o.size, o.spp, 0).final_srgb8();
        println!("{name}: parallax reference in {:.1} s", t.elapsed().as_secs_f64());
        if let Some(dir) = &o.images {
            r.save(dir.join(format!("{name}.reference.parallax.png")))?;
        }
        Some(r)
    } else {
        None
    };
    let mut rows = Vec::new();
    // The reference's first hits along the pixel-centre rays (for the voxel-march knobs; made
    // on first use).
    let mut first_hits: Option<FirstHitImage> = None;
    let mut eval = |hl: &mut Headless, knob: &str, value: &str, presets: Vec<Quality>, s: &RenderSettings, passes: &[&str], metric: EffectMetric, parallax_ref: bool| -> anyhow::Result<()> {
        let (img, timings) = measure(hl, scene, s, o.frames)?;
        let against = match (&ref_parallax, parallax_ref) {
            (Some(r), true) => r,
            _ if metric == EffectMetric::IndirectError => &ref_gi_img[(s.gi.mode.bounces() >= 2) as usize],
            _ => &ref_img,
        };
        let (stats, map) = flip(against, &to_rgb(&img));
        let mut first_hit = None;
        let effect = match metric {
            EffectMetric::None => None,
            EffectMetric::FirstHitVoxels => {
                let r = first_hits.get_or_insert_with(|| FirstHitImage::render(scene, &base, o.size));
                let (_, depth) = hl.render_with_depth(scene, s, 1)?;
                first_hit = first_hit_error(&engine_distances(&depth, r), r);
                if let Some(f) = &first_hit {
                    println!("{name:<8} first hit {knob} {value}: {} of {} covered pixels both hit, error mean {} p95 {} voxels, silhouette mismatch {:.4}", f.both, f.covered, super::report::small(f.mean), super::report::small(f.p95), f.mismatch);
                }
                first_hit.map(|f| f.capped)
            }
            EffectMetric::AoRmse => Some(rmse(&engine_ao(hl, scene, s)?, &reference.ao)),
            EffectMetric::ShadowMismatch => Some(shadow_mismatch(&img, &unshadowed, &reference.sun_visibility, 3.0).0),
            EffectMetric::VoxelIouError => {
                let a = super::voxel_set::agreement(gpu, scene, s.gpu_voxels.resolution)?;
                println!("{name:<8} voxel set {}: exact {} gpu {} IoU {:.4} false positives {:.3}% false negatives {:.3}%", s.gpu_voxels.resolution, a.cpu, a.gpu, a.iou(), 100.0 * a.false_positive_rate(), 100.0 * a.false_negative_rate());
                Some((1.0 - a.iou()) as f32)
            }
            EffectMetric::IndirectError => Some(indirect_error(&engine_indirect(hl, scene, s)?, &reference.indirect_bounces(s.gi.mode.bounces()))),
        };
        if let Some(dir) = &o.images {
            let stem = format!("{name}.{knob}.{value}").replace(['/', ' '], "_");
            img.save(dir.join(format!("{stem}.png")))?;
            map.save(dir.join(format!("{stem}.flip.png")))?;
        }
        let frame_ms: f64 = timings.iter().map(|(_, ms)| ms).sum();
        let pass_ms = if passes.is_empty() { frame_ms } else { affected(&timings, passes) };
        println!(
            "{name:<8} {knob:<18} {value:<8} pass {pass_ms:>8.3} ms  frame {frame_ms:>8.3} ms  FLIP mean {:.4} p95 {:.4} max {:.4}{}",
            stats.mean,
            stats.p95,
            stats.max,
            effect.map(|e| format!("  {} {}", metric.name(), super::report::small(e))).unwrap_or_default()
        );
        rows.push(Row { scene: name.into(), knob: knob.into(), value: value.into(), presets, pass_ms, frame_ms, flip: stats, metric, effect, first_hit });
        Ok(())
    };
    for k in knobs {
        for (i, v) in k.values.iter().enumerate() {
            let mut s = base;
            (k.apply)(&mut s, i);
            let presets = Quality::ALL.iter().copied().filter(|&p| k.preset_value(p) == Some(i)).collect();
            let parallax_ref = super::knobs::reference_settings(k, &base).is_some_and(|r| r.parallax.enabled);
            eval(&mut hl, k.name, v, presets, &s, k.passes, k.metric, parallax_ref)?;
        }
    }
    for p in Quality::ALL {
        let s = sweep_base(&RenderSettings::preset(p));
        // Against the height-mapped reference where the scene has height maps: that is the
        // scene's true surface, so a preset without parallax carries the flat floor's error.
        eval(&mut hl, "preset", p.name(), vec![p], &s, &[], EffectMetric::None, true)?;
    }
    // The presets without bloom (the one effect the reference does not model): how they
    // compare on what it does model.
    for p in Quality::ALL {
        let mut s = sweep_base(&RenderSettings::preset(p));
        s.bloom.enabled = false;
        eval(&mut hl, "preset.modelled", p.name(), vec![p], &s, &[], EffectMetric::None, true)?;
    }
    drop(hl);
    Ok((rows, reference))
}

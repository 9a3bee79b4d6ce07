//! The valid range and the UI label of every numeric render setting, by its settings-file key
//! (`ssao.samples`). The settings file is checked against this table (`file::validate`) and the
//! developer UI builds its sliders from it, so a range is written once, next to the settings.
//! An array setting (a colour) has one entry that applies to each element.
#![deny(unsafe_code)]

/// Range and label of one numeric setting.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Knob {
    /// Settings-file key: `table.field` (or `table.sub.field`, or a top-level `field`).
    pub key: &'static str,
    pub min: f64,
    pub max: f64,
    /// What the UI calls it.
    pub label: &'static str,
    /// The UI slider is logarithmic.
    pub log: bool,
}

const fn k(key: &'static str, min: f64, max: f64, label: &'static str) -> Knob {
    Knob { key, min, max, label, log: false }
}

const fn log(key: &'static str, min: f64, max: f64, label: &'static str) -> Knob {
    Knob { key, min, max, label, log: true }
}

/// Every numeric key of `RenderSettings` (a test checks that the serialized defaults have no
/// numeric key missing here).
pub const KNOBS: &[Knob] = &[
    k("shadow.resolution", 256.0, 8192.0, "shadow map resolution"),
    k("shadow.frustum_size", 0.0, 1000.0, "shadow frustum size (0 = fit)"),
    k("shadow.bias_constant", 0.0, 16.0, "shadow bias"),
    k("shadow.bias_slope", 0.0, 16.0, "shadow slope bias"),
    k("shadow.strength", 0.0, 1.0, "shadow strength"),
    k("shadow.pcf_radius", 0.0, 4.0, "PCF radius"),
    log("shadow.rebuild_quads", 0.0, 1.0e7, "terrain shadow rebuild quads per frame (0 = whole)"),
    log("ssao.radius", 0.01, 10.0, "SSAO radius"),
    k("ssao.bias", 0.0, 0.5, "SSAO bias"),
    k("ssao.strength", 0.1, 8.0, "SSAO strength"),
    k("ssao.samples", 1.0, 32.0, "SSAO samples"),
    k("ssao.blur_radius", 0.0, 8.0, "SSAO blur"),
    k("lighting.background", 0.0, 16.0, "background"),
    k("atmosphere.fog_color", 0.0, 16.0, "fog colour"),
    log("atmosphere.fog_density", 0.0, 1.0, "fog density"),
    k("atmosphere.fog_exponent", 0.5, 4.0, "fog exponent"),
    k("atmosphere.rim_multiplier", 0.0, 8.0, "rim multiplier"),
    k("atmosphere.rim_start", 0.0, 1.0, "rim start"),
    k("atmosphere.rim_end", 0.0, 1.0, "rim end"),
    log("tonemap.exposure", 0.01, 64.0, "exposure"),
    k("tonemap.gamma", 1.0, 3.0, "gamma"),
    k("tonemap.contrast", 0.25, 4.0, "contrast"),
    k("tonemap.brightness", -1.0, 1.0, "brightness"),
    k("fxaa.subpixel", 0.0, 1.0, "FXAA subpixel"),
    k("fxaa.edge_threshold", 0.01, 0.5, "FXAA edge threshold"),
    k("fxaa.edge_threshold_min", 0.0, 0.2, "FXAA edge threshold min"),
    k("light_culling.auto_threshold", 0.0, 4096.0, "auto culling above N lights"),
    log("light_culling.cutoff", 0.0, 0.1, "light range cutoff"),
    k("light_culling.heat_max", 1.0, 256.0, "tile heat map max"),
    k("cascades.count", 1.0, 4.0, "cascades"),
    k("cascades.lambda", 0.0, 1.0, "split lambda"),
    k("cascades.max_distance", 0.0, 10000.0, "shadow distance (0 = scene)"),
    k("cascades.resolution", 256.0, 8192.0, "cascade resolution"),
    k("cascades.blend", 0.0, 0.5, "cascade blend"),
    k("parallax.scale", 0.0, 4.0, "parallax scale"),
    k("parallax.min_steps", 1.0, 256.0, "parallax min steps"),
    k("parallax.max_steps", 1.0, 256.0, "parallax max steps"),
    k("parallax.refinement_steps", 0.0, 16.0, "parallax refinement"),
    log("debug_depth_range", 0.1, 100000.0, "depth range"),
    k("debug.split", 0.0, 1.0, "split (final | channel)"),
    k("debug.animate_period_s", 0.1, 60.0, "animation period (s)"),
    k("debug.gi_mip", 0.0, 9.0, "GI radiance mip shown"),
    k("bloom.threshold", 0.0, 64.0, "bloom threshold"),
    k("bloom.weights", 0.0, 1.0, "bloom colour weight"),
    k("bloom.strength", 0.0, 8.0, "bloom strength"),
    k("bloom.passes", 1.0, crate::render::passes::bloom::MAX_PASSES as f64, "bloom blur passes"),
    log("bloom.max_value", 1.0, 65504.0, "bloom clamp"),
    log("auto_exposure.key", 0.01, 1.0, "key"),
    log("auto_exposure.speed", 0.01, 50.0, "adaptation speed"),
    log("auto_exposure.min_exposure", 0.0001, 1.0, "min exposure"),
    log("auto_exposure.max_exposure", 1.0, 1000.0, "max exposure"),
    k("sky.sun_size_deg", 0.0, 20.0, "sun radius (deg)"),
    log("sky.sun_intensity", 0.0, 1000.0, "sun intensity"),
    log("sky.texture_intensity", 0.01, 100.0, "sky image intensity"),
    k("sky.rotation_deg", -360.0, 360.0, "sky image rotation"),
    log("voxel.max_steps", 1.0, 65536.0, "max steps"),
    log("voxel.step_size", 0.01, 16.0, "projection step (voxels)"),
    k("voxel.iso", 0.0, 1.0, "iso value"),
    k("voxel.ramp_start", 0.0, 1.0, "opacity ramp start"),
    k("voxel.ramp_end", 0.0, 1.0, "opacity ramp end"),
    k("voxel.max_opacity", 0.0, 1.0, "max opacity / voxel"),
    k("voxel.cube_scale", 0.01, 1.0, "cube scale"),
    log("voxel.window.width", 0.0001, 10.0, "window width"),
    k("voxel.window.level", -1.0, 2.0, "window level"),
    k("voxel.clip.box_min", 0.0, 1.0, "clip box min"),
    k("voxel.clip.box_max", 0.0, 1.0, "clip box max"),
    k("voxel.clip.plane", -1.0e6, 1.0e6, "clip plane"),
    log("gpu_voxels.resolution", 8.0, 2048.0, "resolution (longest side)"),
    log("gpu_voxels.volume_size", 0.01, 10000.0, "voxelizer volume size"),
    k("gi.resolution", 8.0, 512.0, "GI volume resolution"),
    k("gi.clip_levels", 1.0, 6.0, "GI clipmap levels"),
    log("gi.clip_voxel", 0.01, 100.0, "GI clipmap finest voxel"),
    k("gi.cones", 1.0, 16.0, "GI diffuse cones"),
    k("gi.aperture_deg", 0.0, 60.0, "GI cone half-angle (0 = from count)"),
    k("gi.step", 0.1, 4.0, "GI cone step (x diameter)"),
    k("gi.max_distance", 0.01, 1.0, "GI max distance (x volume side)"),
    k("gi.cone_offset", 0.0, 8.0, "GI cone offset (voxels)"),
    k("gi.bias", 0.0, 8.0, "GI normal bias (voxels)"),
    k("gi.strength", 0.0, 8.0, "GI strength"),
    k("gi.opacity_max", 0.0, 1.0, "GI mip opacity (0 mean .. 1 max)"),
    k("gi.temporal_blend", 0.02, 1.0, "GI temporal current-frame weight"),
    k("ibl.intensity", 0.0, 16.0, "IBL intensity"),
    k("taa.blend", 0.01, 1.0, "TAA current-frame weight"),
    k("taa.sharpen", 0.0, 1.0, "TAA sharpen"),
    k("taa.depth_tolerance", 0.001, 1.0, "TAA disocclusion tolerance"),
    k("taa.jitter_samples", 1.0, 64.0, "TAA jitter samples"),
];

/// The knob of a key (`None` for keys that are not numeric settings).
pub fn knob(key: &str) -> Option<&'static Knob> {
    KNOBS.iter().find(|k| k.key == key)
}

/// `"must be 1..=32"` for messages.
pub fn describe(k: &Knob) -> String {
    format!("must be {}..={}", k.min, k.max)
}

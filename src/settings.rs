//! Plain data for every tweakable value of the renderer (serde, so the viewer can save/load it).
#![deny(unsafe_code)]
use serde::{Deserialize, Serialize};
mod gi;
pub use gi::{cone_rings, cone_set, GiLayout, GiMips, GiMode, GiSettings, CLIP_LEVELS, CONE_COUNTS};

pub mod ibl;
pub use ibl::IblSettings;
pub mod taa;
pub use taa::{AaMode, TaaSettings};

pub mod file;
pub mod ranges;

/// What the output shows. In a settings file: `view = "final"` or a channel name (`"normal"`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(into = "String", try_from = "String")]
pub enum View {
    /// The lit, tone-mapped image.
    #[default]
    Final,
    /// One G-buffer channel ("xray" in the original).
    Xray(DebugChannel),
}

/// G-buffer channels and derived values the debug view can show. The discriminant is the
/// shader's mode number.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum DebugChannel {
    Depth = 0,
    Normal = 1,
    Albedo = 2,
    Specular = 3,
    Shininess = 4,
    Metallic = 5,
    Roughness = 6,
    Occlusion = 7,
    Emissive = 8,
    Position = 9,
    /// Intermediate images (shown by the debug_image pass).
    ShadowMap = 10,
    Ssao = 11,
    SsaoBlur = 12,
    /// Bloom bright pass and the blurred result (shown in colour by debug_image).
    BloomBright = 13,
    Bloom = 14,
    /// Lights per 16x16 tile of the tiled light culling (heat map).
    LightTiles = 30,
    /// The lit image tinted by shadow cascade (red, green, blue, yellow; untinted: static map).
    Cascades = 31,
    /// Indirect light only (voxel cone tracing; black when GI is off).
    Gi = 32,
    /// The GI radiance volume as voxels at mip `DebugSettings::gi_mip` (black when GI is off).
    GiVoxels = 33,
}

impl View {
    /// "final" or the channel's name (the CLI's `--view` and the settings file's `view`).
    pub fn name(self) -> &'static str {
        match self {
            View::Final => "final",
            View::Xray(c) => c.name(),
        }
    }
}

impl From<View> for String {
    fn from(v: View) -> String {
        v.name().to_string()
    }
}

impl TryFrom<String> for View {
    type Error = String;
    fn try_from(s: String) -> Result<View, String> {
        let names: Vec<&str> = DebugChannel::ALL.iter().map(|c| c.name()).collect();
        DebugChannel::parse(&s).ok_or_else(|| format!("unknown view '{s}'; one of: final, {}", names.join(", ")))
    }
}

impl DebugChannel {
    pub const ALL: [DebugChannel; 19] = [
        DebugChannel::Depth,
        DebugChannel::Normal,
        DebugChannel::Albedo,
        DebugChannel::Specular,
        DebugChannel::Shininess,
        DebugChannel::Metallic,
        DebugChannel::Roughness,
        DebugChannel::Occlusion,
        DebugChannel::Emissive,
        DebugChannel::Position,
        DebugChannel::ShadowMap,
        DebugChannel::Ssao,
        DebugChannel::SsaoBlur,
        DebugChannel::BloomBright,
        DebugChannel::Bloom,
        DebugChannel::LightTiles,
        DebugChannel::Cascades,
        DebugChannel::Gi,
        DebugChannel::GiVoxels,
    ];

    pub fn name(self) -> &'static str {
        match self {
            DebugChannel::Depth => "depth",
            DebugChannel::Normal => "normal",
            DebugChannel::Albedo => "albedo",
            DebugChannel::Specular => "specular",
            DebugChannel::Shininess => "shininess",
            DebugChannel::Metallic => "metallic",
            DebugChannel::Roughness => "roughness",
            DebugChannel::Occlusion => "occlusion",
            DebugChannel::Emissive => "emissive",
            DebugChannel::Position => "position",
            DebugChannel::ShadowMap => "shadow_map",
            DebugChannel::Ssao => "ssao",
            DebugChannel::SsaoBlur => "ssao_blur",
            DebugChannel::BloomBright => "bloom_bright",
            DebugChannel::Bloom => "bloom",
            DebugChannel::LightTiles => "light_tiles",
            DebugChannel::Cascades => "cascades",
            DebugChannel::Gi => "gi",
            DebugChannel::GiVoxels => "gi_voxels",
        }
    }

    /// Channels of the G-buffer itself (the debug_view pass); the others are intermediates.
    pub fn is_gbuffer(self) -> bool {
        (self as u32) <= DebugChannel::Position as u32
    }

    pub fn parse(s: &str) -> Option<View> {
        if s == "final" {
            return Some(View::Final);
        }
        Self::ALL.iter().find(|c| c.name() == s).map(|&c| View::Xray(c))
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Shading {
    #[default]
    BlinnPhong,
    Phong,
    /// Cook-Torrance metallic-roughness (GGX, height-correlated Smith, Schlick) from the
    /// material's glTF parameters.
    Pbr,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum ToneOperator {
    #[default]
    Reinhard,
    Uncharted2,
    Aces,
    /// Clamp only.
    None,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TonemapSettings {
    pub enabled: bool,
    pub exposure: f32,
    pub gamma: f32,
    pub contrast: f32,
    pub brightness: f32,
    pub operator: ToneOperator,
    /// Apply the colour-grading LUT after the tone operator (the identity LUT unless one was
    /// loaded with `Renderer::set_lut`, see `PostAssets::lut`).
    #[serde(default)]
    pub lut: bool,
    /// Output transfer curve.
    #[serde(default)]
    pub output: ToneOutput,
}

/// How linear colour is encoded for display.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum ToneOutput {
    /// The sRGB curve (the output is an sRGB image); `gamma` other than 2.2 adjusts before it.
    #[default]
    Srgb,
    /// A pure power curve `c^(1/gamma)`.
    Gamma,
}

impl Default for TonemapSettings {
    fn default() -> Self {
        Self { enabled: true, exposure: 1.0, gamma: 2.2, contrast: 1.0, brightness: 0.0, operator: ToneOperator::Reinhard, lut: false, output: ToneOutput::Srgb }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LightingSettings {
    /// Off: albedo + emissive, unlit.
    pub enabled: bool,
    pub shading: Shading,
    pub background: [f32; 3],
}

impl Default for LightingSettings {
    fn default() -> Self {
        Self { enabled: true, shading: Shading::BlinnPhong, background: [0.22, 0.42, 1.0] }
    }
}

/// Steep parallax / parallax occlusion mapping for materials with a height map, in the
/// G-buffer pass. Off by default (see DESIGN-NOTES: the original had it on).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ParallaxSettings {
    pub enabled: bool,
    /// Multiplies each material's height scale (uv units at depth 1).
    pub scale: f32,
    /// Linear-march layers at normal incidence and at grazing view.
    pub min_steps: u32,
    pub max_steps: u32,
    /// Binary-search steps refining the hit between the last two layers (0: plain parallax
    /// occlusion interpolation).
    pub refinement_steps: u32,
}

impl Default for ParallaxSettings {
    fn default() -> Self {
        Self { enabled: false, scale: 1.0, min_steps: 8, max_steps: 32, refinement_steps: 4 }
    }
}

impl ParallaxSettings {
    /// The `DrawPush::parallax` word: (scale or 0, min steps, max steps, refinement steps).
    pub fn push(&self) -> [f32; 4] {
        let min = self.min_steps.clamp(1, 256);
        let max = self.max_steps.clamp(min, 256);
        [if self.enabled { self.scale.max(0.0) } else { 0.0 }, min as f32, max as f32, self.refinement_steps.min(16) as f32]
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GbufferSettings {
    pub enabled: bool,
    /// Draw every material as wireframe (needs fillModeNonSolid).
    pub force_wireframe: bool,
    /// Use material textures (off: constant material values only).
    pub use_materials: bool,
}

impl Default for GbufferSettings {
    fn default() -> Self {
        Self { enabled: true, force_wireframe: false, use_materials: true }
    }
}

/// Shadow map of the main directional light (the first enabled directional light that casts
/// shadows), as the original: rendered once and kept (static) unless `auto_refresh`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ShadowSettings {
    pub enabled: bool,
    /// Re-render every frame (otherwise only when the light, the scene or these settings change).
    pub auto_refresh: bool,
    /// Shadow map side in texels.
    pub resolution: u32,
    /// Half extent of the light's orthographic frustum in world units; 0 fits the scene bounds.
    pub frustum_size: f32,
    /// Rasterizer depth bias: constant factor and slope-scaled factor.
    pub bias_constant: f32,
    pub bias_slope: f32,
    /// Fraction of the light removed in shadow (the original's "strength").
    pub strength: f32,
    /// PCF kernel radius in texels (0 = one tap, 1 = 3x3, 2 = 5x5 ...).
    pub pcf_radius: u32,
    /// Rotate the PCF kernel per pixel (trades banding for noise).
    pub pcf_randomize: bool,
    /// Static map rebuilds caused by a streamed meshed terrain (new chunks, the window moving)
    /// are spread over frames, drawing at most about this many terrain quads per frame into a
    /// second map while the previous one keeps lighting (0: the whole map at once).
    pub rebuild_quads: u32,
}

impl Default for ShadowSettings {
    fn default() -> Self {
        Self { enabled: true, auto_refresh: false, resolution: 2048, frustum_size: 0.0, bias_constant: 1.25, bias_slope: 1.75, strength: 0.85, pcf_radius: 1, pcf_randomize: false, rebuild_quads: 10_000 }
    }
}

/// Cascaded shadow maps for the main directional light (instead of the single static map;
/// bias, PCF and strength come from `ShadowSettings`). Off by default: see DESIGN-NOTES.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CascadeSettings {
    pub enabled: bool,
    /// Cascades (1..=4).
    pub count: u32,
    /// Practical split scheme: 0 uniform, 1 logarithmic splits.
    pub lambda: f32,
    /// Shadowed view distance; 0 reaches the far side of the scene bounds.
    pub max_distance: f32,
    /// Side of each cascade in texels.
    pub resolution: u32,
    /// Fraction of each cascade's depth range over which it blends into the next (0 = hard).
    pub blend: f32,
    /// Snap each cascade to its texel grid (stable, shimmer-free shadows).
    pub snap: bool,
}

impl Default for CascadeSettings {
    fn default() -> Self {
        Self { enabled: false, count: 4, lambda: 0.75, max_distance: 0.0, resolution: 1024, blend: 0.1, snap: true }
    }
}

/// Screen-space ambient occlusion (hemisphere kernel, tiled 4x4 rotation, blur), scaling the
/// ambient term.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SsaoSettings {
    pub enabled: bool,
    /// Hemisphere radius in world units.
    pub radius: f32,
    /// Depth bias in world units (against self-occlusion).
    pub bias: f32,
    /// Exponent applied to the AO factor.
    pub strength: f32,
    /// Kernel samples (1..=32).
    pub samples: u32,
    /// Blur radius in texels (0 = no blur pass).
    pub blur_radius: u32,
    /// Compute at half resolution.
    pub half_resolution: bool,
}

impl Default for SsaoSettings {
    fn default() -> Self {
        Self { enabled: true, radius: 1.0, bias: 0.025, strength: 2.0, samples: 16, blur_radius: 2, half_resolution: false }
    }
}

/// FXAA (Lottes) on the tone-mapped image, with the original's parameters and a show-edges view.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FxaaSettings {
    pub enabled: bool,
    /// Sub-pixel aliasing removal (0 off .. 1 soft).
    pub subpixel: f32,
    /// Local contrast (relative to the brightest neighbour) needed to treat a pixel as an edge.
    pub edge_threshold: f32,
    /// Minimum absolute contrast (skips dark areas).
    pub edge_threshold_min: f32,
    /// Paint detected edges red instead of filtering (debug).
    pub show_edges: bool,
}

impl Default for FxaaSettings {
    fn default() -> Self {
        Self { enabled: true, subpixel: 0.75, edge_threshold: 0.166, edge_threshold_min: 0.0833, show_edges: false }
    }
}

/// Distance fog and rim light, applied in the lighting pass (as the original's Effects tool).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AtmosphereSettings {
    pub fog: bool,
    pub fog_color: [f32; 3],
    /// Per world unit.
    pub fog_density: f32,
    /// Fog factor = 1 - exp(-(density * distance)^exponent).
    pub fog_exponent: f32,
    pub rim: bool,
    pub rim_multiplier: f32,
    /// Rim ramps from `rim_start` to `rim_end` of 1 - n.v (0 facing the camera, 1 at the silhouette).
    pub rim_start: f32,
    pub rim_end: f32,
}

impl Default for AtmosphereSettings {
    fn default() -> Self {
        Self { fog: false, fog_color: [0.6, 0.65, 0.72], fog_density: 0.04, fog_exponent: 2.0, rim: false, rim_multiplier: 0.6, rim_start: 0.55, rim_end: 1.0 }
    }
}

/// How the lighting pass finds the lights that reach a pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum LightCulling {
    /// Every light for every pixel (the original's loop).
    Off,
    /// Per 16x16 tile light lists from a compute pass.
    Tiled,
    /// Tiled when the frame has more than `LightCullingSettings::auto_threshold` lights.
    #[default]
    Auto,
}

/// Tiled light culling and the finite light range it relies on.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LightCullingSettings {
    pub mode: LightCulling,
    /// Lights above which `Auto` culls (below, the culling pass costs more than it saves).
    pub auto_threshold: u32,
    /// Radiance at which a point/spot light's range ends (its attenuation is windowed to
    /// exactly 0 there, with or without culling); 0 = unbounded lights, no culling benefit.
    pub cutoff: f32,
    /// Lights per tile shown as red in the heat-map xray.
    pub heat_max: u32,
}

impl Default for LightCullingSettings {
    fn default() -> Self {
        Self { mode: LightCulling::Auto, auto_threshold: 32, cutoff: 1.0 / 256.0, heat_max: 64 }
    }
}

impl LightCullingSettings {
    /// Whether the culling pass runs for a frame with `lights` lights.
    pub fn active(&self, lights: usize) -> bool {
        match self.mode {
            LightCulling::Off => false,
            LightCulling::Tiled => lights > 0,
            LightCulling::Auto => lights > self.auto_threshold as usize,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct RenderSettings {
    pub view: View,
    pub gbuffer: GbufferSettings,
    pub shadow: ShadowSettings,
    pub ssao: SsaoSettings,
    pub lighting: LightingSettings,
    pub atmosphere: AtmosphereSettings,
    pub tonemap: TonemapSettings,
    pub fxaa: FxaaSettings,
    #[serde(default)]
    pub light_culling: LightCullingSettings,
    #[serde(default)]
    pub cascades: CascadeSettings,
    #[serde(default)]
    pub parallax: ParallaxSettings,
    /// Distance mapped to black in the linear-depth debug view.
    pub debug_depth_range: DepthRange,
    /// The xray's split screen (off by default).
    #[serde(default)]
    pub debug: DebugSettings,
    #[serde(default)]
    pub bloom: BloomSettings,
    #[serde(default)]
    pub auto_exposure: AutoExposureSettings,
    #[serde(default)]
    pub sky: SkySettings,
    /// Voxel volumes of the scene: cubes, first-hit ray march or accumulation.
    pub voxel: VoxelRenderSettings,
    /// Scene voxel source: GPU voxelization of the scene's meshes inside the frame.
    #[serde(default)]
    pub gpu_voxels: GpuVoxelSettings,
    /// Image-based lighting from the sky (off by default).
    #[serde(default)]
    pub ibl: IblSettings,
    /// Temporal anti-aliasing (off by default; replaces FXAA when on).
    #[serde(default)]
    pub taa: TaaSettings,
    /// Global illumination (voxel cone tracing; off by default), see `settings::gi`.
    #[serde(default)]
    pub gi: GiSettings,
    /// Helpers drawn over the view by the developer UI (`ui::helpers`).
    #[serde(default)]
    pub helpers: HelperSettings,
}

/// Outlines the developer UI draws over the view (nothing the renderer draws).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HelperSettings {
    /// The GPU voxelizer's grid as a box.
    pub voxelizer_volume: bool,
    /// The main (culling) camera's frustum, while the view uses another camera.
    pub main_camera_frustum: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DepthRange(pub f32);

/// The original's split-screen xray: with an xray view, the final image left of `split` (a
/// fraction of the width) and the chosen channel right of it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DebugSettings {
    pub split_enabled: bool,
    /// Where the split is, 0 (all channel) ..= 1 (all final).
    pub split: f32,
    /// The original's "animate": the split sweeps across the view and back.
    pub animate: bool,
    /// Seconds of one sweep there and back.
    pub animate_period_s: f32,
    /// The mip of the GI radiance volume the `gi_voxels` xray shows (0 = the voxels injected).
    pub gi_mip: u32,
}

impl Default for DebugSettings {
    fn default() -> Self {
        Self { split_enabled: false, split: 0.5, animate: false, animate_period_s: 4.0, gi_mip: 0 }
    }
}

impl DebugSettings {
    /// The animated split at `time` seconds: a triangle wave from 0 (t = 0) to 1 (half a
    /// period) and back, so the view sweeps from all channel to all final and back.
    pub fn animated_split(&self, time: f64) -> f32 {
        let period = f64::from(self.animate_period_s.max(0.01));
        let phase = (time / period).rem_euclid(1.0);
        (1.0 - (2.0 * phase - 1.0).abs()) as f32
    }

    /// The split position when the split screen applies to `view`, clamped to 0..=1.
    pub fn split_for(&self, view: View) -> Option<f32> {
        (self.split_enabled && matches!(view, View::Xray(_))).then(|| self.split.clamp(0.0, 1.0))
    }
}

impl Default for DepthRange {
    fn default() -> Self {
        DepthRange(100.0)
    }
}

/// Bloom on the HDR image, as the original: bright pass by threshold on colour-weighted
/// luminance, repeated separable gaussian blurs (ping-pong, at half or quarter resolution),
/// added back before tone mapping with a strength.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BloomSettings {
    pub enabled: bool,
    /// Luminance (weighted by `weights`) above which light blooms.
    pub threshold: f32,
    /// Colour weight of the threshold luminance (default: Rec. 709 luma).
    pub weights: [f32; 3],
    /// Bloom added to the HDR colour = strength x blurred bright pass.
    pub strength: f32,
    /// Blur passes (each one horizontal + one vertical 9-tap gaussian), 1..=16.
    pub passes: u32,
    /// Work at a quarter of the output resolution instead of half.
    pub quarter_resolution: bool,
    /// Every HDR texel is clamped to this before blooming (NaN/Inf become 0), so a single
    /// extreme texel cannot flood the frame and no sum can overflow fp16.
    pub max_value: f32,
}

impl Default for BloomSettings {
    fn default() -> Self {
        Self { enabled: false, threshold: 2.0, weights: [0.2126, 0.7152, 0.0722], strength: 1.0, passes: 4, quarter_resolution: false, max_value: 64.0 }
    }
}

impl BloomSettings {
    /// Downsampling factor of the bloom images.
    pub fn factor(&self) -> u32 {
        if self.quarter_resolution { 4 } else { 2 }
    }
}

/// Automatic exposure: the log-average luminance of the HDR image sets exposure = key / average,
/// clamped, and adapted over time. The tone-map `exposure` multiplies it (compensation).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AutoExposureSettings {
    pub enabled: bool,
    /// Middle grey the average luminance is mapped to.
    pub key: f32,
    /// Adaptation rate per second (exposure moves by 1 - exp(-speed * dt) towards the target).
    pub speed: f32,
    pub min_exposure: f32,
    pub max_exposure: f32,
}

impl Default for AutoExposureSettings {
    fn default() -> Self {
        Self { enabled: false, key: 0.18, speed: 2.0, min_exposure: 0.05, max_exposure: 16.0 }
    }
}

/// The sky drawn where nothing was rasterised (reverse-Z depth 0): a cubemap or equirectangular
/// image when `Renderer::set_sky` loaded one (see `PostAssets::sky`), otherwise a procedural
/// gradient (from `lighting.background`) with a sun disc in the main directional light's
/// direction. Off: lighting's flat gradient background. Not fogged.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SkySettings {
    pub enabled: bool,
    /// Angular radius of the sun disc in degrees (0: no disc).
    pub sun_size_deg: f32,
    /// Radiance of the sun disc relative to the light's diffuse colour x intensity.
    pub sun_intensity: f32,
    /// Multiplier of a loaded sky image (radiance scale).
    pub texture_intensity: f32,
    /// Rotation of a loaded sky image about +Y, degrees.
    pub rotation_deg: f32,
}

impl Default for SkySettings {
    fn default() -> Self {
        Self { enabled: true, sun_size_deg: 1.5, sun_intensity: 12.0, texture_intensity: 1.0, rotation_deg: 0.0 }
    }
}

/// Files the post-processing chain loads (kept apart from the per-frame `RenderSettings`, which
/// is plain `Copy` data; loading is fallible and done once, by `Renderer::set_post_assets`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct PostAssets {
    /// 256x16 strip LUT PNG (16 slices of 16x16; x = red + 16 blue, y = green, top row green 0).
    pub lut: Option<std::path::PathBuf>,
    pub sky: SkySource,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
pub enum SkySource {
    /// The procedural sky.
    #[default]
    Procedural,
    /// Six face images in the order +X, -X, +Y, -Y, +Z, -Z (square, equal sizes).
    Cubemap([std::path::PathBuf; 6]),
    /// One equirectangular (longitude x latitude, 2:1) image.
    Equirect(std::path::PathBuf),
}

/// Quality presets (`--quality`): what each effect costs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Quality {
    Low,
    Medium,
    #[default]
    High,
    Ultra,
}

impl Quality {
    pub const ALL: [Quality; 4] = [Quality::Low, Quality::Medium, Quality::High, Quality::Ultra];

    pub fn name(self) -> &'static str {
        match self {
            Quality::Low => "low",
            Quality::Medium => "medium",
            Quality::High => "high",
            Quality::Ultra => "ultra",
        }
    }

    pub fn parse(s: &str) -> Result<Quality, String> {
        Self::ALL.iter().copied().find(|q| q.name() == s).ok_or_else(|| format!("unknown quality '{s}'; one of: low, medium, high, ultra"))
    }
}

impl RenderSettings {
    /// The anti-aliasing this frame uses: TAA when on, else FXAA when on.
    pub fn aa_mode(&self) -> AaMode {
        if self.taa.enabled {
            AaMode::Taa
        } else if self.fxaa.enabled {
            AaMode::Fxaa
        } else {
            AaMode::Off
        }
    }

    /// Selects one anti-aliasing mode (the others off).
    pub fn set_aa_mode(&mut self, m: AaMode) {
        self.taa.enabled = m == AaMode::Taa;
        self.fxaa.enabled = m == AaMode::Fxaa;
    }

    /// The settings of a quality preset (everything not listed keeps its default):
    ///
    /// | preset | shadow map | PCF | SSAO | bloom | FXAA |
    /// |---|---|---|---|---|---|
    /// | low | 1024 | 0 (1 tap) | off | off | off |
    /// | medium | 2048 | 1 (3x3) | 8 samples, full res | 2 passes, quarter res | on |
    /// | high | 2048 | 1 (3x3) | 8 samples, full res | 4 passes, half res | on |
    /// | ultra | 4096 | 1 (3x3) | 8 samples, full res | 6 passes, half res | on |
    ///
    /// Auto exposure is left as it is by default (off): it changes the look, not the cost.
    /// Every effect on at once: the ultra preset plus cascades, parallax, PBR, tiled culling
    /// (auto, with the scattered lights' cutoff), auto exposure, fog, rim and the LUT (the
    /// all-effects test and the soak).
    pub fn all_effects() -> Self {
        let mut s = Self::preset(Quality::Ultra);
        s.cascades.enabled = true;
        s.parallax.enabled = true;
        s.lighting.shading = Shading::Pbr;
        s.light_culling.mode = LightCulling::Auto;
        s.light_culling.cutoff = crate::scene::light::SCATTER_CUTOFF;
        s.auto_exposure.enabled = true;
        s.atmosphere.fog = true;
        s.atmosphere.fog_density = 0.03;
        s.atmosphere.rim = true;
        s.tonemap.lut = true;
        s
    }

    pub fn preset(q: Quality) -> Self {
        let d = Self::default();
        let (shadow_res, pcf, ssao, bloom, fxaa) = match q {
            Quality::Low => (1024, 0, None, None, false),
            // Medium traces SSAO at full resolution: at half resolution Sponza's AO RMSE rose
            // 0.083 -> 0.116 and FLIP 0.0157 -> 0.0187, putting medium behind low (no SSAO).
            Quality::Medium => (2048, 1, Some((8, false, 2)), Some((2, true)), true),
            // High and ultra take 8 SSAO samples and ultra a 3x3 PCF kernel with a blur of 2:
            // against ray-traced AO and exact shadow visibility (`voxen bench quality`, demo
            // and Sponza at 320x180, docs/quality/quality.md), 16 and 32 samples gave a higher
            // AO RMSE than 8 in both scenes (the kernel's bias, not its noise, dominates once
            // blurred), a blur of 3 was slower with no lower error, and 5x5 PCF put 16 % of
            // Sponza's pixels in the wrong shadow state (3x3: 0.35 %).
            Quality::High => (2048, 1, Some((8, false, 2)), Some((4, false)), true),
            Quality::Ultra => (4096, 1, Some((8, false, 2)), Some((6, false)), true),
        };
        Self {
            shadow: ShadowSettings { resolution: shadow_res, pcf_radius: pcf, ..d.shadow },
            ssao: match ssao {
                Some((samples, half_resolution, blur_radius)) => SsaoSettings { enabled: true, samples, half_resolution, blur_radius, ..d.ssao },
                None => SsaoSettings { enabled: false, ..d.ssao },
            },
            bloom: match bloom {
                Some((passes, quarter_resolution)) => BloomSettings { enabled: true, passes, quarter_resolution, ..d.bloom },
                None => BloomSettings { enabled: false, ..d.bloom },
            },
            fxaa: FxaaSettings { enabled: fxaa, ..d.fxaa },
            // Parallax costs a height-field march per pixel and still aliases near the horizon
            // (see DESIGN-NOTES), so it is off at low. Medium uses 2-8 layers: against the
            // reference's exact height-field hit (`bench quality --knobs parallax.steps`, demo
            // 320x180) they give FLIP 0.0695 vs 0.0692 for 8-32 and 0.109 with parallax off.
            parallax: match q {
                Quality::Low => ParallaxSettings { enabled: false, ..d.parallax },
                Quality::Medium => ParallaxSettings { enabled: true, min_steps: 2, max_steps: 8, ..d.parallax },
                Quality::High | Quality::Ultra => ParallaxSettings { enabled: true, ..d.parallax },
            },
            ..d
        }
    }
}

/// How the scene's voxel volumes are drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum VoxelRenderMode {
    /// No voxel pass.
    Off,
    /// One cube per occupied voxel with a visible face (compute + indirect draw + geometry shader).
    Cubes,
    /// Full-screen ray march (first hit into the G-buffer; scalar volumes may accumulate instead).
    #[default]
    RayMarch,
}

/// What the ray march does with scalar (density) volumes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum ScalarMode {
    /// First voxel with value >= `iso`, shaded with the gradient normal (into the G-buffer).
    #[default]
    Iso,
    /// Front-to-back compositing through the transfer function onto the lit image
    /// ("composite"; optionally shaded and pre-integrated).
    Accumulate,
    /// Maximum intensity projection: the transfer function at the largest value on the ray.
    Mip,
    /// Minimum intensity projection: at the smallest value on the ray.
    MinIp,
    /// The transfer function at the mean value along the ray (an X-ray-like projection).
    Average,
}

impl ScalarMode {
    pub const ALL: [ScalarMode; 5] = [ScalarMode::Iso, ScalarMode::Accumulate, ScalarMode::Mip, ScalarMode::MinIp, ScalarMode::Average];

    /// The CLI name (`--scalar-mode`).
    pub fn name(self) -> &'static str {
        match self {
            ScalarMode::Iso => "iso",
            ScalarMode::Accumulate => "composite",
            ScalarMode::Mip => "mip",
            ScalarMode::MinIp => "minip",
            ScalarMode::Average => "average",
        }
    }

    pub fn parse(s: &str) -> Result<ScalarMode, String> {
        match s.to_ascii_lowercase().as_str() {
            "accumulate" => Ok(ScalarMode::Accumulate),
            s => ScalarMode::ALL.into_iter().find(|m| m.name() == s).ok_or_else(|| format!("unknown scalar mode '{s}'; one of: iso, composite, mip, minip, average")),
        }
    }

    /// Whether the mode draws over the lit image (volume_accum) rather than into the G-buffer.
    pub fn is_projection(self) -> bool {
        self != ScalarMode::Iso
    }
}

/// Clipping of scalar volumes (iso and projections), in volume-normalised coordinates (0..1 per
/// axis over the volume's box): an axis-aligned box and one plane.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ClipSettings {
    /// Kept box: min corner and max corner.
    pub box_min: [f32; 3],
    pub box_max: [f32; 3],
    /// Plane (nx, ny, nz, d): the points p with dot(n, p) >= d are kept (the normal points into
    /// the kept part).
    pub plane: Option<[f32; 4]>,
}

impl Default for ClipSettings {
    fn default() -> Self {
        Self { box_min: [0.0; 3], box_max: [1.0; 3], plane: None }
    }
}

impl ClipSettings {
    /// The kept box clamped to the volume (0..1 per axis); a non-finite corner component is
    /// the volume's own bound.
    pub fn box_bounds(&self) -> ([f32; 3], [f32; 3]) {
        (self.box_min.map(|x| if x.is_finite() { x.clamp(0.0, 1.0) } else { 0.0 }), self.box_max.map(|x| if x.is_finite() { x.clamp(0.0, 1.0) } else { 1.0 }))
    }
}

/// The legacy two-colour presets of the accumulate mode's colour ramp (and iso surfaces'
/// colour) when no colour map or transfer-function file is set; the transfer function itself
/// is `scene::transfer::TransferFunction`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum TfPreset {
    /// Black-body: dark red to yellow-white.
    #[default]
    Hot,
    /// Grey ramp.
    Grayscale,
    /// Blue to cyan-white.
    Cool,
}

impl TfPreset {
    pub const ALL: [TfPreset; 3] = [TfPreset::Hot, TfPreset::Grayscale, TfPreset::Cool];

    /// (colour at the ramp start, colour at the ramp end), linear RGB (HDR).
    pub fn colors(self) -> ([f32; 3], [f32; 3]) {
        match self {
            TfPreset::Hot => ([1.2, 0.15, 0.02], [3.0, 2.6, 1.4]),
            TfPreset::Grayscale => ([0.2, 0.2, 0.2], [2.0, 2.0, 2.0]),
            TfPreset::Cool => ([0.05, 0.2, 1.2], [1.6, 2.6, 3.0]),
        }
    }
}

/// Settings of the voxel passes (volume_march, voxel_raster, volume_accum).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VoxelRenderSettings {
    pub mode: VoxelRenderMode,
    pub scalar: ScalarMode,
    /// Ray-march iterations per pixel (a voxel, brick or coarse-cell step each): the accuracy knob.
    pub max_steps: u32,
    /// Accumulate mode: sample spacing in voxels.
    pub step_size: f32,
    /// Scalar volumes: normalised value (0..1) of the iso surface / of a cube's occupancy.
    pub iso: f32,
    pub transfer: TfPreset,
    /// Transfer function opacity ramp: normalised values where opacity starts and ends.
    pub ramp_start: f32,
    pub ramp_end: f32,
    /// Opacity per voxel of travel at the ramp end.
    pub max_opacity: f32,
    /// Cube edge relative to the voxel (1 = touching cubes).
    pub cube_scale: f32,
    /// Show normals (as colour) instead of the voxel colour.
    pub show_normals: bool,
    /// Scalar transfer function's colours from a built-in colour map (over the whole window,
    /// with the ramp's opacity); `None`: the `transfer` preset's two-colour ramp. A transfer
    /// function file (`Renderer::set_transfer_function`) overrides both.
    #[serde(default)]
    pub colormap: Option<crate::scene::transfer::Colormap>,
    /// CT-style window (width, level in normalised data units) mapped onto the transfer
    /// function; `None`: the function's own range (0..1 for presets and colour maps).
    #[serde(default)]
    pub window: Option<crate::scene::transfer::Window>,
    /// Composite mode: gradient (central differences) Blinn-Phong shading by the main
    /// directional light.
    #[serde(default)]
    pub shading: bool,
    /// Composite mode: pre-integrated transfer function (Engel et al. 2001), accurate at large steps.
    #[serde(default)]
    pub preintegrated: bool,
    #[serde(default)]
    pub clip: ClipSettings,
}

impl Default for VoxelRenderSettings {
    fn default() -> Self {
        Self {
            mode: VoxelRenderMode::RayMarch,
            scalar: ScalarMode::Iso,
            max_steps: 512,
            step_size: 0.5,
            iso: 0.25,
            transfer: TfPreset::Hot,
            ramp_start: 0.05,
            ramp_end: 0.8,
            max_opacity: 0.25,
            cube_scale: 1.0,
            show_normals: false,
            colormap: None,
            window: None,
            shading: false,
            preintegrated: false,
            clip: ClipSettings::default(),
        }
    }
}

/// Scene voxel source "GPU voxelization of the scene's meshes": the renderer voxelizes every
/// mesh instance on the GPU into a volume placed on the meshes' bounds (fitted when the source
/// is created) and draws it with the voxel passes, without a CPU round trip. Off by default.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GpuVoxelSettings {
    pub enabled: bool,
    /// Voxels along the longest side of the meshes' bounds (at most maxImageDimension3D).
    pub resolution: u32,
    /// Re-voxelize every frame (the original's real-time mode); otherwise once, then only when
    /// `Renderer::request_revoxelize` is called.
    pub auto_refresh: bool,
    /// Draw only the voxels (the meshes are voxelized but not rasterized or shadowed).
    pub hide_meshes: bool,
    /// Where the voxelizer's grid is: fitted to the meshes' bounds, or (the original's) a cube
    /// of side `volume_size` just in front of the main camera, following it when re-voxelized.
    pub placement: VoxelizerPlacement,
    /// Side of the cube in front of the main camera (world units).
    pub volume_size: f32,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum VoxelizerPlacement {
    #[default]
    FitMeshes,
    InFrontOfCamera,
}

impl Default for GpuVoxelSettings {
    fn default() -> Self {
        Self { enabled: false, resolution: 128, auto_refresh: false, hide_meshes: false, placement: VoxelizerPlacement::FitMeshes, volume_size: 10.0 }
    }
}

impl GpuVoxelSettings {
    /// The voxelizer cube in front of `camera` (min corner, side): centred `volume_size / 2`
    /// along the view direction from the eye, so the eye sits on its near face. None when the
    /// grid is fitted to the meshes.
    pub fn camera_box(&self, camera: &crate::scene::Camera) -> Option<([f32; 3], f32)> {
        if self.placement != VoxelizerPlacement::InFrontOfCamera {
            return None;
        }
        let side = self.volume_size.max(1e-3);
        let centre = camera.position + camera.forward().as_dvec3() * (side as f64 * 0.5);
        let min = centre - glam::DVec3::splat(side as f64 * 0.5);
        Some((min.as_vec3().to_array(), side))
    }
}

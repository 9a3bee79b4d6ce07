//! Plain data for every tweakable value of the renderer (serde, so the viewer can save/load it).
#![deny(unsafe_code)]
use serde::{Deserialize, Serialize};

/// What the output shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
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
}

impl DebugChannel {
    pub const ALL: [DebugChannel; 13] = [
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
pub struct TonemapSettings {
    pub enabled: bool,
    pub exposure: f32,
    pub gamma: f32,
    pub contrast: f32,
    pub brightness: f32,
    pub operator: ToneOperator,
}

impl Default for TonemapSettings {
    fn default() -> Self {
        Self { enabled: true, exposure: 1.0, gamma: 2.2, contrast: 1.0, brightness: 0.0, operator: ToneOperator::Reinhard }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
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

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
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
}

impl Default for ShadowSettings {
    fn default() -> Self {
        Self { enabled: true, auto_refresh: false, resolution: 2048, frustum_size: 0.0, bias_constant: 1.25, bias_slope: 1.75, strength: 0.85, pcf_radius: 1, pcf_randomize: false }
    }
}

/// Screen-space ambient occlusion (hemisphere kernel, tiled 4x4 rotation, blur), scaling the
/// ambient term.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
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

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct RenderSettings {
    pub view: View,
    pub gbuffer: GbufferSettings,
    pub shadow: ShadowSettings,
    pub ssao: SsaoSettings,
    pub lighting: LightingSettings,
    pub atmosphere: AtmosphereSettings,
    pub tonemap: TonemapSettings,
    pub fxaa: FxaaSettings,
    /// Distance mapped to black in the linear-depth debug view.
    pub debug_depth_range: DepthRange,
    /// Voxel volumes of the scene: cubes, first-hit ray march or accumulation.
    pub voxel: VoxelRenderSettings,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DepthRange(pub f32);

impl Default for DepthRange {
    fn default() -> Self {
        DepthRange(100.0)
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
    /// Front-to-back compositing through the transfer function onto the lit image.
    Accumulate,
}

/// Colour and opacity ramps of the accumulate mode (and the colour of iso surfaces).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum TransferFunction {
    /// Black-body: dark red to yellow-white.
    #[default]
    Hot,
    /// Grey ramp.
    Grayscale,
    /// Blue to cyan-white.
    Cool,
}

impl TransferFunction {
    pub const ALL: [TransferFunction; 3] = [TransferFunction::Hot, TransferFunction::Grayscale, TransferFunction::Cool];

    /// (colour at the ramp start, colour at the ramp end), linear RGB (HDR).
    pub fn colors(self) -> ([f32; 3], [f32; 3]) {
        match self {
            TransferFunction::Hot => ([1.2, 0.15, 0.02], [3.0, 2.6, 1.4]),
            TransferFunction::Grayscale => ([0.2, 0.2, 0.2], [2.0, 2.0, 2.0]),
            TransferFunction::Cool => ([0.05, 0.2, 1.2], [1.6, 2.6, 3.0]),
        }
    }
}

/// Settings of the voxel passes (volume_march, voxel_raster, volume_accum).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct VoxelRenderSettings {
    pub mode: VoxelRenderMode,
    pub scalar: ScalarMode,
    /// Ray-march iterations per pixel (a voxel, brick or coarse-cell step each): the accuracy knob.
    pub max_steps: u32,
    /// Accumulate mode: sample spacing in voxels.
    pub step_size: f32,
    /// Scalar volumes: normalised value (0..1) of the iso surface / of a cube's occupancy.
    pub iso: f32,
    pub transfer: TransferFunction,
    /// Transfer function opacity ramp: normalised values where opacity starts and ends.
    pub ramp_start: f32,
    pub ramp_end: f32,
    /// Opacity per voxel of travel at the ramp end.
    pub max_opacity: f32,
    /// Cube edge relative to the voxel (1 = touching cubes).
    pub cube_scale: f32,
    /// Show normals (as colour) instead of the voxel colour.
    pub show_normals: bool,
}

impl Default for VoxelRenderSettings {
    fn default() -> Self {
        Self {
            mode: VoxelRenderMode::RayMarch,
            scalar: ScalarMode::Iso,
            max_steps: 512,
            step_size: 0.5,
            iso: 0.25,
            transfer: TransferFunction::Hot,
            ramp_start: 0.05,
            ramp_end: 0.8,
            max_opacity: 0.25,
            cube_scale: 1.0,
            show_normals: false,
        }
    }
}

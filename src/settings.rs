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
}

impl DebugChannel {
    pub const ALL: [DebugChannel; 10] = [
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
        }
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

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct RenderSettings {
    pub view: View,
    pub gbuffer: GbufferSettings,
    pub lighting: LightingSettings,
    pub tonemap: TonemapSettings,
    /// Distance mapped to black in the linear-depth debug view.
    pub debug_depth_range: DepthRange,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DepthRange(pub f32);

impl Default for DepthRange {
    fn default() -> Self {
        DepthRange(100.0)
    }
}

//! Global illumination settings (issue #12): voxel cone tracing over a radiance volume fitted to
//! the scene's static meshes (`render::gi`). Off by default: with `GiMode::Off` no GI pass is
//! added and the lighting pass compiles without `WITH_GI`.
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum GiMode {
    #[default]
    Off,
    /// Voxel cone tracing (Crassin et al. 2011): one bounded volume; one diffuse bounce.
    Vct,
    /// Voxel cone tracing with a second bounce: each voxel gathers the first bounce through
    /// the same cones before the pixels trace (`passes::gi_bounce`).
    VctTwoBounces,
}

impl GiMode {
    pub const ALL: [GiMode; 3] = [GiMode::Off, GiMode::Vct, GiMode::VctTwoBounces];

    pub fn name(self) -> &'static str {
        match self {
            GiMode::Off => "off",
            GiMode::Vct => "vct",
            GiMode::VctTwoBounces => "vct2",
        }
    }

    /// Diffuse bounces the indirect light carries (0 with GI off).
    pub fn bounces(self) -> u32 {
        match self {
            GiMode::Off => 0,
            GiMode::Vct => 1,
            GiMode::VctTwoBounces => 2,
        }
    }

    /// Parses `off` / `vct` / `vct2` (the `--gi` flag), naming the accepted values on error.
    pub fn parse(s: &str) -> Result<GiMode, String> {
        Self::ALL.into_iter().find(|m| m.name() == s).ok_or_else(|| format!("unknown GI mode '{s}'; one of: off, vct, vct2"))
    }
}

/// How the radiance volume's coarse mips are built (`shaders/gi_mip*.comp`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum GiMips {
    /// One 2x2x2 mean per texel (opacity by `GiSettings::opacity_max`): cheapest, but a wall
    /// thinner than a coarse texel is diluted (its light averaged with the empty texels beside
    /// it) or leaks (its opacity averaged). The default: against the reference it is the closer
    /// of the two on the demo's open view, and far cheaper (Sponza from outside now favours the
    /// anisotropic chains: docs/DESIGN-NOTES.md, "GI: a second bounce, chains that see a voxel
    /// from the side it faces").
    #[default]
    Isotropic,
    /// Six directional mip chains (Crassin et al. 2011, section 5.2): per direction of travel,
    /// the two children along the axis composited front to back, then the four columns
    /// averaged; a cone reads the three chains facing it, weighted by its direction squared. A
    /// thin wall stays opaque and keeps its radiance seen face on: less leak and a brighter
    /// bounce indoors (the Sponza courtyard), about 3x the tracing cost. The first level sees
    /// each voxel's light only from the side its surface faces (its normal), so a sunlit ledge
    /// does not light the wall under it.
    Anisotropic,
}

impl GiMips {
    pub const ALL: [GiMips; 2] = [GiMips::Isotropic, GiMips::Anisotropic];

    pub fn name(self) -> &'static str {
        match self {
            GiMips::Isotropic => "isotropic",
            GiMips::Anisotropic => "anisotropic",
        }
    }
}

/// Where the radiance voxels are: one volume fitted to the scene, or camera-centred clipmaps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum GiLayout {
    /// One volume over the scene's meshes and colour volumes (`GiSettings::resolution` voxels
    /// along its longest side): a bounded scene at its best resolution.
    #[default]
    Bounded,
    /// `GiSettings::clip_levels` cubes of `resolution`³ voxels centred on the camera, each
    /// twice the voxel size of the one inside it (`render::gi::clipmap`): open scenes and the
    /// streamed terrain. A level that the camera has left behind is scrolled: the voxels it
    /// keeps are copied, only the new slab is voxelized. Isotropic mips, one bounce.
    Clipmap,
}

impl GiLayout {
    pub const ALL: [GiLayout; 2] = [GiLayout::Bounded, GiLayout::Clipmap];

    pub fn name(self) -> &'static str {
        match self {
            GiLayout::Bounded => "bounded",
            GiLayout::Clipmap => "clipmap",
        }
    }

    /// Parses `bounded` / `clipmap` (the `--gi-layout` flag), naming the accepted values on error.
    pub fn parse(s: &str) -> Result<GiLayout, String> {
        Self::ALL.into_iter().find(|m| m.name() == s).ok_or_else(|| format!("unknown GI layout '{s}'; one of: bounded, clipmap"))
    }
}

/// Clipmap levels the GI accepts (`GiSettings::clip_levels`).
pub const CLIP_LEVELS: std::ops::RangeInclusive<u32> = 1..=6;

/// The diffuse cone counts with a fixed direction set (`cone_set`).
pub const CONE_COUNTS: [u32; 5] = [1, 5, 6, 9, 16];

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GiSettings {
    pub mode: GiMode,
    /// One volume fitted to the scene or camera-centred clipmaps.
    pub layout: GiLayout,
    /// Voxels along the longest side of the scene's mesh bounds (cubic voxels); with clipmaps,
    /// voxels along each level's side.
    pub resolution: u32,
    /// Clipmap levels (`CLIP_LEVELS`), each twice the size of the one inside it.
    pub clip_levels: u32,
    /// Voxel size of the finest clipmap level (world units).
    pub clip_voxel: f32,
    /// Diffuse cones around the normal: one of `CONE_COUNTS`.
    pub cones: u32,
    /// Half-angle of the diffuse cones in degrees; 0 = from the cone count (the cones split the
    /// hemisphere's solid angle evenly, at most 60 degrees).
    pub aperture_deg: f32,
    /// Cone step as a fraction of the cone diameter at the sample.
    pub step: f32,
    /// Maximum cone length as a fraction of the volume's longest side (with clipmaps, of the
    /// coarsest level's side).
    pub max_distance: f32,
    /// Distance (voxels) along the cone where sampling starts.
    pub cone_offset: f32,
    /// Offset (voxels) of the cone apex along the surface normal (self-intersection bias).
    pub bias: f32,
    /// Multiplier of the indirect light added to the lit image.
    pub strength: f32,
    /// Cone-traced ambient occlusion of the ambient term.
    pub ao: bool,
    /// One specular cone along the reflection vector (aperture from shininess / roughness).
    pub specular: bool,
    /// Opacity of a coarse mip texel: 0 = the mean of its children, 1 = their maximum (leak
    /// mitigation: walls stay opaque at coarse mips, at the cost of some bounce light).
    /// Isotropic mips only.
    pub opacity_max: f32,
    /// Isotropic or anisotropic (six directional) mips.
    pub mips: GiMips,
    /// Trace one pixel of every 2x2 block (a quarter of the cones) and upsample with depth and
    /// normal weights (`passes::gi_trace`, `lighting.comp`).
    pub half_res: bool,
    /// Accumulate the traced indirect light over frames (a history reprojected with the
    /// camera's motion, clamped to the current neighbourhood), turning the cone set per pixel
    /// and per frame so the history averages more directions than one frame traces.
    pub temporal: bool,
    /// Weight of the current frame in the temporal average (0.02..1; 1 = no history).
    pub temporal_blend: f32,
    /// Shadow the sun's injected light with its static shadow map (when shadows are on without
    /// cascades) instead of the ray march through the voxel occupancy.
    pub shadow_map: bool,
}

impl Default for GiSettings {
    fn default() -> Self {
        Self {
            mode: GiMode::Off,
            layout: GiLayout::Bounded,
            resolution: 64,
            clip_levels: 4,
            clip_voxel: 0.25,
            cones: 6,
            aperture_deg: 0.0,
            step: 0.5,
            max_distance: 0.5,
            cone_offset: 1.0,
            bias: 1.5,
            strength: 1.0,
            ao: true,
            specular: false,
            opacity_max: 1.0,
            mips: GiMips::default(),
            half_res: false,
            temporal: false,
            temporal_blend: 0.1,
            shadow_map: true,
        }
    }
}

impl GiSettings {
    pub fn enabled(&self) -> bool {
        self.mode != GiMode::Off
    }

    /// The clipmap's level count (`clip_levels` within `CLIP_LEVELS`).
    pub fn clip_level_count(&self) -> u32 {
        self.clip_levels.clamp(*CLIP_LEVELS.start(), *CLIP_LEVELS.end())
    }

    /// The diffuse cone count actually traced (the nearest supported count at or below
    /// `cones`, at least 1).
    pub fn cone_count(&self) -> u32 {
        CONE_COUNTS.iter().rev().copied().find(|&c| c <= self.cones).unwrap_or(1)
    }

    /// Half-angle of the diffuse cones (radians).
    pub fn aperture(&self) -> f32 {
        if self.aperture_deg > 0.0 {
            return self.aperture_deg.clamp(1.0, 80.0).to_radians();
        }
        // Solid angle 2 pi / n per cone: 2 pi (1 - cos a) = 2 pi / n.
        let n = self.cone_count() as f32;
        (1.0 - 1.0 / n).acos().min(60f32.to_radians())
    }
}

/// One diffuse cone set: rings of cones around the normal (`(count, polar angle in degrees)`,
/// the first ring with count 1 is the normal itself). The shader (`include/gi.glsl`,
/// `gi_cone_dir`) builds the same directions from the same table.
pub fn cone_rings(count: u32) -> &'static [(u32, f32)] {
    match count {
        1 => &[(1, 0.0)],
        5 => &[(1, 0.0), (4, 50.0)],
        6 => &[(1, 0.0), (5, 55.0)],
        9 => &[(1, 0.0), (8, 50.0)],
        _ => &[(1, 0.0), (5, 30.0), (10, 62.0)],
    }
}

/// The cone directions (tangent space, z = normal) and weights (cosine-weighted, sum 1) of a
/// supported count.
pub fn cone_set(count: u32) -> Vec<([f32; 3], f32)> {
    let mut out = Vec::new();
    for (r, &(n, polar)) in cone_rings(count).iter().enumerate() {
        let t = polar.to_radians();
        for k in 0..n {
            // Rings alternate their phase so that two rings do not line up.
            let phi = (k as f32 + 0.5 * (r % 2) as f32) * std::f32::consts::TAU / n as f32;
            out.push(([t.sin() * phi.cos(), t.sin() * phi.sin(), t.cos()], t.cos()));
        }
    }
    let sum: f32 = out.iter().map(|c| c.1).sum();
    out.iter_mut().for_each(|c| c.1 /= sum);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cone_sets_have_their_count_unit_directions_and_weights_summing_to_one() {
        for n in CONE_COUNTS {
            let set = cone_set(n);
            assert_eq!(set.len() as u32, n);
            let sum: f32 = set.iter().map(|c| c.1).sum();
            assert!((sum - 1.0).abs() < 1e-5, "{n}: weights sum {sum}");
            for (d, w) in &set {
                let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                assert!((len - 1.0).abs() < 1e-5 && d[2] > 0.0 && *w > 0.0);
            }
        }
    }

    #[test]
    fn cone_count_snaps_and_mode_parses() {
        let s = |cones| GiSettings { cones, ..Default::default() }.cone_count();
        assert_eq!((s(0), s(1), s(5), s(7), s(16), s(40)), (1, 1, 5, 6, 16, 16));
        assert_eq!(GiMode::parse("vct"), Ok(GiMode::Vct));
        assert_eq!(GiMode::parse("vct2"), Ok(GiMode::VctTwoBounces));
        assert_eq!(GiMode::ALL.map(GiMode::bounces), [0, 1, 2]);
        assert!(GiMode::parse("on").unwrap_err().contains("off, vct"));
        assert!(!GiSettings::default().enabled());
        assert_eq!(GiLayout::parse("clipmap"), Ok(GiLayout::Clipmap));
        assert!(GiLayout::parse("clip").unwrap_err().contains("bounded, clipmap"));
        assert_eq!(GiSettings { clip_levels: 0, ..Default::default() }.clip_level_count(), 1);
        assert_eq!(GiSettings { clip_levels: 9, ..Default::default() }.clip_level_count(), 6);
        let a = GiSettings { cones: 16, ..Default::default() }.aperture().to_degrees();
        assert!((a - 20.36).abs() < 0.1, "{a}");
    }
}

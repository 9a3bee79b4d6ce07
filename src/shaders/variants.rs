//! Shader variants: a shader compiled once per valid combination of feature `#define`s, keyed by
//! a bit set (bit `i` = `defines[i]`). Shared by `build.rs` (which compiles every valid key and
//! generates `gen::<file>::VARIANTS`) and the shader library (which recompiles them on hot
//! reload), so the table below is the one place a variant's defines are named. The Rust side
//! wraps a key in a bitflags type per pass (e.g. `render::passes::lighting::LightingFeatures`)
//! whose bits follow `defines`. No dependencies: `build.rs` includes this file by path.
#![allow(dead_code)]

/// One shader compiled in variants.
pub struct VariantSpec {
    /// The file in `shaders/` (key 0 is this file with no define).
    pub file: &'static str,
    /// The `#define` of each key bit, lowest bit first.
    pub defines: &'static [&'static str],
    /// `(bits, needed)`: a key with any of `bits` must also hold all of `needed`.
    pub requires: &'static [(u32, u32)],
}

/// The lighting pass: shadow map, shadow atlas (cascades, spot cells; needs the map), SSAO,
/// tiled light lists, image-based lighting, voxel cone-traced GI (the traced images of
/// `gi_trace.comp`).
pub const LIGHTING: VariantSpec = VariantSpec {
    file: "lighting.comp",
    defines: &["WITH_SHADOWS", "WITH_SHADOW_ATLAS", "WITH_AO", "WITH_TILES", "WITH_IBL", "WITH_GI"],
    requires: &[(0b0010, 0b0001)],
};

/// The GI trace: through the isotropic mips, or the six directional chains of anisotropic mips;
/// over one bounded volume or the clipmap's levels (isotropic only).
pub const GI_TRACE: VariantSpec = VariantSpec { file: "gi_trace.comp", defines: &["WITH_GI_ANISO", "WITH_GI_CLIPMAP"], requires: &[] };

/// GI injection: every light shadowed by the occupancy march, or the sun by its static map;
/// with or without the emissive meshes' emission volume.
pub const GI_INJECT: VariantSpec = VariantSpec { file: "gi_inject.comp", defines: &["WITH_SHADOW_MAP", "WITH_EMISSION"], requires: &[] };

/// GI second bounce: the voxels gather the first bounce through its isotropic mips or the six
/// directional chains built from it.
pub const GI_BOUNCE: VariantSpec = VariantSpec { file: "gi_bounce.comp", defines: &["WITH_GI_ANISO"], requires: &[] };

/// A level of the GI directional chains: plain, or the first level from mip 0 with each
/// voxel's light seen only from the side its surface faces (its normal volume).
pub const GI_MIP_ANISO: VariantSpec = VariantSpec { file: "gi_mip_aniso.comp", defines: &["WITH_FACING"], requires: &[] };

/// The radiance volume's voxel view: the same two ways of reading the mips.
pub const GI_VOXEL_VIEW: VariantSpec = VariantSpec { file: "gi_voxel_view.comp", defines: &["WITH_GI_ANISO"], requires: &[] };

/// Projections of scalar volumes: pre-integrated transfer function (a 2D table) or not.
pub const VOLUME_ACCUM: VariantSpec = VariantSpec { file: "volume_accum.comp", defines: &["WITH_PREINTEGRATION"], requires: &[] };

/// Every shader that is compiled in variants.
pub const SPECS: &[VariantSpec] = &[LIGHTING, VOLUME_ACCUM, GI_TRACE, GI_VOXEL_VIEW, GI_INJECT, GI_BOUNCE, GI_MIP_ANISO];

impl VariantSpec {
    /// A key is valid when it names only known defines and meets every requirement.
    pub fn is_valid(&self, key: u32) -> bool {
        let known = (1u32 << self.defines.len()) - 1;
        key & !known == 0 && self.requires.iter().all(|&(bits, needed)| key & bits == 0 || key & needed == needed)
    }

    /// Every valid key, ascending (0 first).
    pub fn keys(&self) -> Vec<u32> {
        (0..1u32 << self.defines.len()).filter(|&k| self.is_valid(k)).collect()
    }

    /// The defines of `key`, in bit order.
    pub fn defines_of(&self, key: u32) -> Vec<&'static str> {
        self.defines.iter().enumerate().filter(|(i, _)| key & (1 << i) != 0).map(|(_, d)| *d).collect()
    }

    /// A readable name of one variant: `lighting.comp[WITH_SHADOWS,WITH_AO]` (the bare file for 0).
    pub fn label(&self, key: u32) -> String {
        if key == 0 {
            self.file.to_string()
        } else {
            format!("{}[{}]", self.file, self.defines_of(key).join(","))
        }
    }
}

/// The variant table of `file`, when it is compiled in variants.
pub fn spec_of(file: &str) -> Option<&'static VariantSpec> {
    SPECS.iter().find(|s| s.file == file)
}

/// The keys `file` is compiled with: its valid keys, or only 0 for an ordinary shader.
pub fn keys_of(file: &str) -> Vec<u32> {
    spec_of(file).map(|s| s.keys()).unwrap_or_else(|| vec![0])
}

/// The defines of `file`'s variant `key` (none for an ordinary shader).
pub fn defines_of(file: &str, key: u32) -> Vec<&'static str> {
    spec_of(file).map(|s| s.defines_of(key)).unwrap_or_default()
}

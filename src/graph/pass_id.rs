//! Typed pass identity: timings, culling reports, tests and UI rows name passes by `PassId`,
//! never by matching strings. The human-readable name (`Display`) is the debug label.
use std::fmt;

/// Which pass. Passes that exist once per volume / level carry their index; `Other` is for
/// tools and tests that add ad-hoc passes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum PassId {
    Shadow,
    VoxelShadow(u16),
    Gbuffer,
    VolumeMarch,
    VoxelRaster(u16),
    /// Point cloud `n` drawn as points / splats into the G-buffer.
    PointSplat(u16),
    /// Point cloud `n` drawn as discs into the shadow map.
    PointShadow(u16),
    Ssao,
    SsaoBlur,
    LightCull,
    LightTilesView,
    Lighting,
    Sky,
    VolumeAccum,
    BloomBright,
    /// Separable blur `level` along x (`vertical` false) or y.
    BloomBlur { vertical: bool, level: u8 },
    ExposureReduce,
    ExposureAdapt,
    Tonemap,
    Fxaa,
    DebugView,
    DebugImage,
    /// The split-screen xray: final image | channel.
    XraySplit,
    Ui,
    /// The UI's texture uploads (egui's font atlas, thumbnails) before the "ui" pass.
    UiUpload,
    Readback,
    /// The G-buffer depth copied to a host buffer (`passes::depth_readback`; bench/tests).
    DepthReadback,
    VoxelizeClear,
    /// GI's static voxels copied under the dynamic instances (`VoxelizeGpuPass::add_copy`).
    VoxelizeCopy,
    Voxelize,
    VoxelizeReadback,
    VoxelConvert,
    /// Resets a volume's face count before `VoxelFaces` appends to it.
    VoxelFacesReset(u16),
    /// Brick occupancy of volume build `n` (a volume rebuilt in this frame).
    VolumeOccupancy(u16),
    VolumeOccupancyCoarse(u16),
    VoxelFaces(u16),
    /// Terrain streaming: the window shift, chunk clears and chunk uploads.
    TerrainShift,
    TerrainUpload,
    /// Clears history / persistent images before their first read (prologue of the graph).
    HistoryClear,
    /// Image-based lighting: the sky into a cube, its box mips (level n), the GGX-prefiltered
    /// specular cube (roughness mip n), the SH irradiance and the BRDF LUT (`passes::ibl`).
    IblCapture,
    IblDownsample(u8),
    IblSpecular(u8),
    IblSh,
    IblBrdfLut,
    /// The TAA resolve (`passes::taa`).
    Taa,
    /// GI: direct light injected into the radiance volume (mip 0), and its mip `n` (1..).
    GiInject,
    GiMip(u16),
    /// GI second bounce: the first-bounce volume's mip `n` (1..; with anisotropic mips its
    /// chains, numbered as `GiMipAniso`), then the gather into the radiance volume's mip 0
    /// (`passes::gi_bounce`).
    GiDirectMip(u16),
    GiBounce,
    /// A scene volume `n` added to the GI voxelization (`passes::gi_volume_voxels`).
    GiVolumeVoxels(u16),
    /// GI anisotropic mips: index (level - 1) * 6 + direction (+x, -x, +y, -y, +z, -z).
    GiMipAniso(u16),
    /// Cone tracing at the trace resolution and its temporal accumulation (`passes::gi_trace`).
    GiTrace,
    GiTemporal,
    /// The radiance volume drawn as voxels (`passes::gi_voxel_view`, the `gi_voxels` xray).
    GiVoxelView,
    /// The ShadowMap tool's preview of the depth atlas: each cell's depth range, then the tiles.
    ShadowPreviewRange,
    ShadowPreview,
    Other(&'static str),
}

impl PassId {
    /// The base name (without an index).
    pub fn base(&self) -> &'static str {
        use PassId::*;
        match self {
            Shadow => "shadow",
            VoxelShadow(_) => "voxel_shadow",
            Gbuffer => "gbuffer",
            VolumeMarch => "volume_march",
            VoxelRaster(_) => "voxel_raster",
            PointSplat(_) => "point_splat",
            PointShadow(_) => "point_shadow",
            Ssao => "ssao",
            SsaoBlur => "ssao.blur",
            LightCull => "light_cull",
            LightTilesView => "light_tiles_view",
            Lighting => "lighting",
            Sky => "sky",
            VolumeAccum => "volume_accum",
            BloomBright => "bloom.bright",
            BloomBlur { .. } => "bloom.blur",
            ExposureReduce => "exposure.reduce",
            ExposureAdapt => "exposure.adapt",
            Tonemap => "tonemap",
            Fxaa => "fxaa",
            DebugView => "debug_view",
            DebugImage => "debug_image",
            XraySplit => "xray_split",
            Ui => "ui",
            UiUpload => "ui.upload",
            Readback => "readback",
            DepthReadback => "readback.depth",
            VoxelizeClear => "voxelize_gpu.clear",
            VoxelizeCopy => "voxelize_gpu.copy",
            Voxelize => "voxelize_gpu",
            VoxelizeReadback => "voxelize_gpu.readback",
            VoxelConvert => "voxel_convert",
            VoxelFacesReset(_) => "voxel_faces.reset",
            VolumeOccupancy(_) => "volume_occupancy",
            VolumeOccupancyCoarse(_) => "volume_occupancy.coarse",
            VoxelFaces(_) => "voxel_faces",
            TerrainShift => "terrain.shift",
            TerrainUpload => "terrain.upload",
            HistoryClear => "history.clear",
            IblCapture => "ibl.capture",
            IblDownsample(_) => "ibl.downsample",
            IblSpecular(_) => "ibl.specular",
            IblSh => "ibl.sh",
            IblBrdfLut => "ibl.brdf_lut",
            Taa => "taa",
            GiInject => "gi.inject",
            GiMip(_) => "gi.mip",
            GiDirectMip(_) => "gi.direct_mip",
            GiBounce => "gi.bounce",
            GiVolumeVoxels(_) => "gi.volume_voxels",
            GiMipAniso(_) => "gi.mip_aniso",
            GiTrace => "gi.trace",
            GiTemporal => "gi.temporal",
            GiVoxelView => "gi.voxel_view",
            ShadowPreviewRange => "shadow.preview_range",
            ShadowPreview => "shadow.preview",
            Other(s) => s,
        }
    }

    /// The per-volume / per-level index (0 for single passes).
    pub fn index(&self) -> u32 {
        use PassId::*;
        match *self {
            VoxelShadow(i) | VoxelRaster(i) | PointSplat(i) | PointShadow(i) | VoxelFacesReset(i) | VolumeOccupancy(i) | VolumeOccupancyCoarse(i) | VoxelFaces(i) | GiMip(i) | GiDirectMip(i) | GiMipAniso(i) | GiVolumeVoxels(i) => i as u32,
            BloomBlur { level, .. } => level as u32,
            IblDownsample(l) | IblSpecular(l) => l as u32,
            _ => 0,
        }
    }

    /// This pass's kind with another index (`PassId::VoxelRaster(0).nth(2)`).
    pub fn nth(self, i: usize) -> Self {
        let i16 = i.min(u16::MAX as usize) as u16;
        use PassId::*;
        match self {
            VoxelShadow(_) => VoxelShadow(i16),
            VoxelRaster(_) => VoxelRaster(i16),
            PointSplat(_) => PointSplat(i16),
            PointShadow(_) => PointShadow(i16),
            VoxelFacesReset(_) => VoxelFacesReset(i16),
            VolumeOccupancy(_) => VolumeOccupancy(i16),
            VolumeOccupancyCoarse(_) => VolumeOccupancyCoarse(i16),
            VoxelFaces(_) => VoxelFaces(i16),
            GiMip(_) => GiMip(i16),
            GiDirectMip(_) => GiDirectMip(i16),
            GiVolumeVoxels(_) => GiVolumeVoxels(i16),
            GiMipAniso(_) => GiMipAniso(i16),
            BloomBlur { vertical, .. } => BloomBlur { vertical, level: i.min(255) as u8 },
            IblDownsample(_) => IblDownsample(i.min(255) as u8),
            IblSpecular(_) => IblSpecular(i.min(255) as u8),
            other => other,
        }
    }

    /// Same kind of pass, any index (`VoxelRaster(1).same_kind(VoxelRaster(0))`).
    pub fn same_kind(&self, o: PassId) -> bool {
        self.base() == o.base()
    }
}

impl fmt::Display for PassId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            PassId::BloomBlur { vertical, level } => write!(f, "bloom.blur.{}{level}", if vertical { "v" } else { "h" }),
            p if p.index() > 0 => write!(f, "{}.{}", p.base(), p.index()),
            p => f.write_str(p.base()),
        }
    }
}

/// Every single pass (index 0) whose name `From<&str>` recognises.
const NAMED: &[PassId] = &[
    PassId::Shadow,
    PassId::VoxelShadow(0),
    PassId::Gbuffer,
    PassId::VolumeMarch,
    PassId::VoxelRaster(0),
    PassId::PointSplat(0),
    PassId::PointShadow(0),
    PassId::Ssao,
    PassId::SsaoBlur,
    PassId::LightCull,
    PassId::LightTilesView,
    PassId::Lighting,
    PassId::Sky,
    PassId::VolumeAccum,
    PassId::BloomBright,
    PassId::ExposureReduce,
    PassId::ExposureAdapt,
    PassId::Tonemap,
    PassId::Fxaa,
    PassId::DebugView,
    PassId::DebugImage,
    PassId::XraySplit,
    PassId::Ui,
    PassId::UiUpload,
    PassId::Readback,
    PassId::DepthReadback,
    PassId::VoxelizeClear,
    PassId::VoxelizeCopy,
    PassId::Voxelize,
    PassId::VoxelizeReadback,
    PassId::VoxelConvert,
    PassId::VoxelFacesReset(0),
    PassId::VolumeOccupancy(0),
    PassId::VolumeOccupancyCoarse(0),
    PassId::VoxelFaces(0),
    PassId::TerrainShift,
    PassId::TerrainUpload,
    PassId::HistoryClear,
    PassId::IblCapture,
    PassId::IblDownsample(0),
    PassId::IblSpecular(0),
    PassId::IblSh,
    PassId::IblBrdfLut,
    PassId::Taa,
    PassId::GiInject,
    PassId::GiMip(0),
    PassId::GiDirectMip(0),
    PassId::GiBounce,
    PassId::GiVolumeVoxels(0),
    PassId::GiMipAniso(0),
    PassId::GiTrace,
    PassId::GiTemporal,
    PassId::GiVoxelView,
    PassId::ShadowPreviewRange,
    PassId::ShadowPreview,
];

/// A known base name maps to its variant (index 0); anything else is `Other`.
impl From<&'static str> for PassId {
    fn from(s: &'static str) -> Self {
        NAMED.iter().copied().find(|p| p.base() == s).unwrap_or(PassId::Other(s))
    }
}

impl serde::Serialize for PassId {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

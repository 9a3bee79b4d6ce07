//! Voxel volumes placed in a scene: a grid of voxels with a world placement (the corner of voxel
//! (0,0,0), the per-axis voxel size and an orientation), holding colours (from the CPU or GPU
//! voxelizer, a `.vox` file, a point cloud) or scalars (raw / `.dat` / NRRD volumes, slice
//! stacks, normalised to 0..1 with the data's real range kept in `value_range`).
#![deny(unsafe_code)]
use super::load::LoadError;
use super::mesh::Aabb;
use crate::voxel::grid::{DenseGrid, DensityGrid};
use crate::voxel::storage::{Voxel, VoxelRead, VoxelWrite};
use glam::{DMat3, DVec3};
use std::path::Path;

/// Largest accepted side (the raster path packs positions in 10 bits; lavapipe's 3D limit is 4096).
pub const MAX_VOLUME_SIDE: u32 = 1024;
/// Largest accepted voxel count (512 MiB as RGBA8).
pub const MAX_VOLUME_VOXELS: u64 = 1 << 27;
/// Largest side and voxel count of a scalar volume: above `MAX_VOLUME_SIDE` /
/// `MAX_VOLUME_VOXELS` (or the device's 3D image limit) the GPU streams it in bricks
/// (`render::volume_stream`); 2^31 voxels are 4 GiB of 16-bit samples.
pub const MAX_SCALAR_SIDE: u32 = 16384;
pub const MAX_SCALAR_VOXELS: u64 = 1 << 31;

/// Voxel payload, x fastest, then y, then z.
#[derive(Clone, Debug, PartialEq)]
pub enum VolumeData {
    /// sRGB colour, alpha 0 = empty.
    Color(Vec<[u8; 4]>),
    /// Scalar normalised to 0..1 as 16-bit unorm.
    Scalar(Vec<u16>),
}

#[derive(Clone, Debug, PartialEq)]
pub struct SceneVolume {
    pub name: String,
    pub dims: [u32; 3],
    /// World position of the corner of voxel (0,0,0) (f64: volumes may be far from the origin).
    pub origin: DVec3,
    /// World size of one voxel along the volume's x, y, z axes (anisotropic for scans whose
    /// header gives different spacings).
    pub voxel_size: DVec3,
    pub data: VolumeData,
    /// The data's real minimum and maximum before normalisation (scalar volumes: the values
    /// 0 and 1 of `VolumeData::Scalar` stand for these; colour volumes: (0, 1), alpha occupancy).
    pub value_range: (f64, f64),
    /// World-from-volume axes (columns: where the volume's x, y, z axes point; orthonormal),
    /// applied about `origin`: a volume point `p` (in voxels) is at
    /// `origin + rotation * (p * voxel_size)`. Identity unless a header's `space directions`
    /// are not axis-aligned. The ray march, the projections, the cubes raster, voxel shadows
    /// and [`SceneVolume::bounds`] honour it (a mirror, determinant -1, too).
    pub rotation: DMat3,
}

fn check_dims(name: &str, dims: [u32; 3], len: usize, scalar: bool) -> Result<(), String> {
    let (max_side, max_voxels) = if scalar { (MAX_SCALAR_SIDE, MAX_SCALAR_VOXELS) } else { (MAX_VOLUME_SIDE, MAX_VOLUME_VOXELS) };
    if dims.iter().any(|&d| d == 0 || d > max_side) {
        return Err(format!("volume '{name}': size {}x{}x{} outside 1..={max_side} per side", dims[0], dims[1], dims[2]));
    }
    let total = dims.iter().map(|&d| d as u64).product::<u64>();
    if total > max_voxels {
        return Err(format!("volume '{name}': {}x{}x{} = {total} voxels exceeds the limit of {max_voxels}", dims[0], dims[1], dims[2]));
    }
    let n = dims.iter().map(|&d| d as usize).product::<usize>();
    if n != len {
        return Err(format!("volume '{name}': {len} values for {}x{}x{} voxels", dims[0], dims[1], dims[2]));
    }
    Ok(())
}

impl SceneVolume {
    /// A colour volume from any voxel storage (e.g. the CPU voxelizer's brick map).
    pub fn from_voxels(name: &str, src: &dyn VoxelRead, origin: DVec3, voxel_size: DVec3) -> Result<Self, String> {
        let dims = src.dims();
        check_dims(name, dims, dims.iter().map(|&d| d as usize).product(), false)?;
        let mut data = vec![[0u8; 4]; dims.iter().map(|&d| d as usize).product()];
        src.for_each_occupied(&mut |p, v: Voxel| {
            let i = p[0] as usize + dims[0] as usize * (p[1] as usize + dims[1] as usize * p[2] as usize);
            data[i] = [v.rgba[0], v.rgba[1], v.rgba[2], 255];
        });
        Ok(Self { name: name.into(), dims, origin, voxel_size, data: VolumeData::Color(data), value_range: (0.0, 1.0), rotation: DMat3::IDENTITY })
    }

    /// A scalar volume, normalised by the grid's finite range (non-finite values become 0).
    pub fn from_density(name: &str, g: &DensityGrid, origin: DVec3, voxel_size: DVec3) -> Result<Self, String> {
        check_dims(name, g.dims, g.data.len(), true)?;
        let (lo, hi) = g.range().unwrap_or((0.0, 1.0));
        // in f64: for wide integer data (u32, i64) an f32 (v - lo) / span loses the low steps
        let (lo, hi) = (lo as f64, hi as f64);
        let span = if hi > lo { hi - lo } else { 1.0 };
        let data = g
            .data
            .iter()
            .map(|&v| if v.is_finite() { (((v as f64 - lo) / span).clamp(0.0, 1.0) * 65535.0).round() as u16 } else { 0 })
            .collect();
        Ok(Self { name: name.into(), dims: g.dims, origin, voxel_size, data: VolumeData::Scalar(data), value_range: (lo, hi), rotation: DMat3::IDENTITY })
    }

    /// A scalar volume from samples already normalised to 16-bit (`data`, x fastest) standing
    /// for values `value_range` (for generated data too large for a `DensityGrid`).
    pub fn from_samples(name: &str, dims: [u32; 3], data: Vec<u16>, value_range: (f64, f64), origin: DVec3, voxel_size: DVec3) -> Result<Self, String> {
        check_dims(name, dims, data.len(), true)?;
        Ok(Self { name: name.into(), dims, origin, voxel_size, data: VolumeData::Scalar(data), value_range, rotation: DMat3::IDENTITY })
    }

    /// The same volume with world-from-volume axes `rotation` (see the field).
    pub fn with_rotation(mut self, rotation: DMat3) -> Self {
        self.rotation = rotation;
        self
    }

    /// The normalised scalar at `p` mapped back to the data's units (`value_range`).
    pub fn value(&self, p: [u32; 3]) -> Option<f64> {
        match &self.data {
            VolumeData::Scalar(s) if p.iter().zip(self.dims).all(|(&c, d)| c < d) => {
                let (lo, hi) = self.value_range;
                Some(lo + (hi - lo) * s[self.index(p)] as f64 / 65535.0)
            }
            _ => None,
        }
    }

    pub fn is_scalar(&self) -> bool {
        matches!(self.data, VolumeData::Scalar(_))
    }

    pub fn index(&self, p: [u32; 3]) -> usize {
        p[0] as usize + self.dims[0] as usize * (p[1] as usize + self.dims[1] as usize * p[2] as usize)
    }

    /// Whether voxel `p` is solid: alpha > 0, or for scalars value >= `iso` (0..1).
    pub fn occupied(&self, p: [u32; 3], iso: f32) -> bool {
        if p.iter().zip(self.dims).any(|(&c, d)| c >= d) {
            return false;
        }
        let i = self.index(p);
        match &self.data {
            VolumeData::Color(c) => c[i][3] > 0,
            VolumeData::Scalar(s) => s[i] as f32 / 65535.0 >= iso,
        }
    }

    /// Solid voxels (see `occupied`).
    pub fn occupied_count(&self, iso: f32) -> usize {
        match &self.data {
            VolumeData::Color(c) => c.iter().filter(|v| v[3] > 0).count(),
            VolumeData::Scalar(s) => s.iter().filter(|&&v| v as f32 / 65535.0 >= iso).count(),
        }
    }

    /// Solid voxels as a dense grid (for the CPU DDA and meshers).
    pub fn to_dense(&self, iso: f32) -> DenseGrid {
        let mut g = DenseGrid::new(self.dims);
        for z in 0..self.dims[2] {
            for y in 0..self.dims[1] {
                for x in 0..self.dims[0] {
                    if self.occupied([x, y, z], iso) {
                        let rgba = match &self.data {
                            VolumeData::Color(c) => c[self.index([x, y, z])],
                            VolumeData::Scalar(_) => [255; 4],
                        };
                        g.set([x, y, z], Voxel::from_rgba(rgba));
                    }
                }
            }
        }
        g
    }

    /// One line for users: name, size, voxel size, and for scalars the real value range.
    pub fn summary(&self) -> String {
        let d = self.dims;
        let v = self.voxel_size;
        let mut s = format!("volume '{}': {}x{}x{} voxels of {:.4}x{:.4}x{:.4}", self.name, d[0], d[1], d[2], v.x, v.y, v.z);
        if self.is_scalar() {
            s += &format!(", values {} .. {}", self.value_range.0, self.value_range.1);
        }
        if self.rotation != DMat3::IDENTITY {
            s += " (rotated)";
        }
        s
    }

    /// Size of the whole grid along the volume's own axes.
    pub fn extent(&self) -> DVec3 {
        DVec3::new(self.dims[0] as f64, self.dims[1] as f64, self.dims[2] as f64) * self.voxel_size
    }

    /// World bounds (of the rotated box when `rotation` is not the identity).
    pub fn bounds(&self) -> Aabb {
        let size = self.extent();
        if self.rotation == DMat3::IDENTITY {
            return Aabb::new(self.origin, self.origin + size);
        }
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for i in 0..8 {
            let c = DVec3::new(
                if i & 1 == 0 { 0.0 } else { size.x },
                if i & 2 == 0 { 0.0 } else { size.y },
                if i & 4 == 0 { 0.0 } else { size.z },
            );
            let w = self.origin + self.rotation * c;
            lo = lo.min(w);
            hi = hi.max(w);
        }
        Aabb::new(lo, hi)
    }
}

/// Voxel size and corner placing a grid of `dims` voxels spaced `spacing` (header units, per
/// axis) about `extent` world units across along its longest side, centred on the origin in x
/// and z and, when `centre_y`, in y too (else standing on y = 0). `axes` turns the box
/// (world-from-volume); the centre of the turned box stays where the unturned one's would be.
pub fn place_volume(dims: [u32; 3], spacing: [f64; 3], axes: DMat3, extent: f64, centre_y: bool) -> (DVec3, DVec3) {
    let physical = DVec3::new(dims[0] as f64 * spacing[0], dims[1] as f64 * spacing[1], dims[2] as f64 * spacing[2]);
    let longest = physical.max_element();
    let s = if longest > 0.0 && longest.is_finite() { extent / longest } else { 1.0 };
    let voxel = DVec3::from_array(spacing) * s;
    let size = physical * s;
    let centre = DVec3::new(0.0, if centre_y { 0.0 } else { size.y * 0.5 }, 0.0);
    // corner = centre - axes * (size / 2): the box's middle lands on `centre`
    (centre - axes * (size * 0.5), voxel)
}

/// The corner of voxel (0,0,0) of a volume whose header puts the centre of sample (0,0,0) at
/// `space_origin` (NRRD `space origin`, header units), once `place_volume` has scaled the
/// header's `spacing` to world voxels of `voxel` size: the header's space scaled by the same
/// factor, so the origin moves the volume while its size stays `place_volume`'s.
pub fn space_origin_corner(space_origin: DVec3, spacing: [f64; 3], axes: DMat3, voxel: DVec3) -> DVec3 {
    let scale = if spacing[0] > 0.0 { voxel.x / spacing[0] } else { 1.0 };
    space_origin * scale - axes * (voxel * 0.5)
}

/// Loads a `.vox` (MagicaVoxel, z-up: turned to y-up), a scalar volume (`.dat`, `.nrrd`,
/// `.nhdr`) or a folder of PNG/TIFF slices as a scene holding one volume centred on the origin,
/// about `extent` world units along its longest side. Scalar volumes keep the header's per-axis
/// spacing (`.dat` `SliceThickness`, NRRD `spacings` / `space directions`), so an anisotropic
/// scan keeps its proportions; non-axis-aligned `space directions` set `SceneVolume::rotation`;
/// an NRRD `space origin` places the volume (see [`space_origin_corner`]) instead of centring it.
pub fn load_volume_scene(path: &Path, extent: f64) -> Result<super::Scene, LoadError> {
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).unwrap_or_default();
    let name = path.file_stem().and_then(|s| s.to_str()).unwrap_or("volume").to_string();
    let map_err = load_error_from_io;
    let volume = if path.is_dir() {
        let g = crate::voxel::io::slices::load_slice_stack(path, MAX_VOLUME_SIDE, MAX_VOLUME_VOXELS).map_err(map_err)?;
        let (origin, size) = place_volume(g.dims, [1.0; 3], DMat3::IDENTITY, extent, true);
        SceneVolume::from_density(&name, &g, origin, size).map_err(|e| LoadError::unsupported(path, e))?
    } else {
        match ext.as_str() {
            "vox" => {
                let (map, _) = crate::voxel::io::vox::load_vox_volume(path, MAX_VOLUME_SIDE, MAX_VOLUME_VOXELS).map_err(map_err)?;
                let d = map.dims();
                // MagicaVoxel z-up (x, y, z) -> y-up (x, z, -y): a rotation, not a mirror.
                let dims = [d[0], d[2], d[1]];
                let mut g = DenseGrid::new(dims);
                map.for_each_occupied(&mut |p, v| {
                    g.set([p[0], p[2], d[1] - 1 - p[1]], v);
                });
                let (origin, size) = place_volume(dims, [1.0; 3], DMat3::IDENTITY, extent, false);
                SceneVolume::from_voxels(&name, &g, origin, size).map_err(|e| LoadError::malformed(path, e))?
            }
            "dat" | "nrrd" | "nhdr" => {
                let (g, geo) = crate::voxel::io::raw::load_volume_with_geometry(path, MAX_VOLUME_SIDE, MAX_VOLUME_VOXELS).map_err(map_err)?;
                let (centred, size) = place_volume(g.dims, geo.spacing, geo.axes, extent, true);
                let origin = geo.origin.map_or(centred, |o| space_origin_corner(o, geo.spacing, geo.axes, size));
                SceneVolume::from_density(&name, &g, origin, size).map_err(|e| LoadError::unsupported(path, e))?.with_rotation(geo.axes)
            }
            _ => {
                return Err(LoadError::unsupported(
                    path,
                    format!("file type '.{ext}' is not a volume (expected .vox, .dat, .nrrd, .nhdr or a folder of slices)"),
                ))
            }
        }
    };
    let mut scene = super::Scene::new(name);
    scene.volumes.push(volume);
    Ok(scene)
}

/// A voxel I/O error as a [`LoadError`] on the same file: a missing file stays
/// [`LoadError::NotFound`], an error about the samples behind a header stays
/// [`LoadError::Referenced`] (naming both files).
pub fn load_error_from_io(e: crate::voxel::io::IoError) -> LoadError {
    use crate::voxel::io::IoError;
    match e {
        IoError::Io { path, source } => LoadError::io(&path, source),
        IoError::Referenced { path, what, source } => LoadError::Referenced { path, what, source: Box::new(load_error_from_io(*source)) },
        e => {
            // IoError's message starts with the path, which LoadError adds again.
            let path = e.path().to_path_buf();
            let msg = e.to_string();
            let prefix = format!("{}: ", path.display());
            LoadError::malformed(&path, msg.strip_prefix(&prefix).unwrap_or(&msg))
        }
    }
}

/// Whether `path` names a volume file (by extension) or a folder (a slice stack).
pub fn is_volume_file(path: &Path) -> bool {
    path.is_dir() || matches!(
        path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref(),
        Some("vox") | Some("dat") | Some("nrrd") | Some("nhdr")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn density_normalises_and_occupancy_follows_iso() {
        let g = DensityGrid::from_fn([4, 2, 2], |p| p[0] as f32 * 10.0);
        let v = SceneVolume::from_density("d", &g, DVec3::ZERO, DVec3::ONE).expect("volume");
        assert!(v.is_scalar());
        assert!(!v.occupied([0, 0, 0], 0.5) && v.occupied([3, 1, 1], 0.5) && v.occupied([2, 0, 0], 0.5));
        assert_eq!(v.occupied_count(0.5), 8);
        assert!(!v.occupied([4, 0, 0], 0.0), "outside is empty");
        assert_eq!(v.bounds().max, DVec3::new(4.0, 2.0, 2.0));
        let bad = DensityGrid { dims: [2, 2, 2], data: vec![0.0; 3] };
        assert!(SceneVolume::from_density("bad", &bad, DVec3::ZERO, DVec3::ONE).is_err());
        let huge = DensityGrid { dims: [2048, 2048, 1024], data: Vec::new() };
        let e = SceneVolume::from_density("huge", &huge, DVec3::ZERO, DVec3::ONE).expect_err("too big");
        assert!(e.contains("huge") && e.contains("exceeds"), "{e}");
    }
}

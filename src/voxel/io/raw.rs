//! Raw scalar volumes → [`DensityGrid`]: dimensions/type from arguments ([`RawSpec`]), from an
//! Inviwo `.dat` header, or from an NRRD header ([`super::nrrd`]: attached or detached, `raw` or
//! `gzip` encoding). Values are converted to f32 unchanged (no normalisation); the header's voxel
//! spacing and axis directions come back as a [`VolumeGeometry`].

use std::io::Read;
use std::path::{Path, PathBuf};

use glam::{DMat3, DVec3};

use super::{read_file, IoError};
use crate::voxel::grid::DensityGrid;

pub use super::nrrd::parse_nrrd;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScalarType {
    U8,
    I8,
    U16,
    I16,
    U32,
    I32,
    U64,
    I64,
    F32,
    F64,
}

impl ScalarType {
    pub fn size(self) -> usize {
        match self {
            ScalarType::U8 | ScalarType::I8 => 1,
            ScalarType::U16 | ScalarType::I16 => 2,
            ScalarType::U32 | ScalarType::I32 | ScalarType::F32 => 4,
            ScalarType::U64 | ScalarType::I64 | ScalarType::F64 => 8,
        }
    }
    /// Parses Inviwo (`UCHAR`, `USHORT`, `FLOAT`, `UINT8`, ...) and NRRD type names with every
    /// alias the NRRD format lists (teem.sourceforge.net/nrrd/format.html#type: `signed char`,
    /// `uchar`, `short int`, `unsigned short int`, `longlong`, `unsigned long long int`,
    /// `int64_t`, ...). Case and runs of spaces do not matter.
    pub fn parse(s: &str) -> Option<Self> {
        let norm = s.split_whitespace().collect::<Vec<_>>().join(" ").to_ascii_lowercase();
        Some(match norm.as_str() {
            "uchar" | "uint8" | "uint8_t" | "unsigned char" => ScalarType::U8,
            "char" | "int8" | "int8_t" | "signed char" => ScalarType::I8,
            "ushort" | "uint16" | "uint16_t" | "unsigned short" | "unsigned short int" => ScalarType::U16,
            "short" | "int16" | "int16_t" | "short int" | "signed short" | "signed short int" => ScalarType::I16,
            "uint" | "uint32" | "uint32_t" | "unsigned int" => ScalarType::U32,
            "int" | "int32" | "int32_t" | "signed int" => ScalarType::I32,
            "ulonglong" | "uint64" | "uint64_t" | "unsigned long long" | "unsigned long long int" => ScalarType::U64,
            "longlong" | "int64" | "int64_t" | "long long" | "long long int" | "signed long long" | "signed long long int" => ScalarType::I64,
            "float" | "float32" => ScalarType::F32,
            "double" | "float64" => ScalarType::F64,
            _ => return None,
        })
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Endian {
    Little,
    Big,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RawSpec {
    pub dims: [u32; 3],
    pub ty: ScalarType,
    pub endian: Endian,
    /// Bytes to skip before the samples.
    pub offset: u64,
}

/// Decodes samples from `bytes` (x fastest). `path` only names the source in errors.
pub fn decode_raw(path: &Path, bytes: &[u8], spec: &RawSpec) -> Result<DensityGrid, IoError> {
    let n = spec.dims.iter().try_fold(1usize, |a, &d| a.checked_mul(d as usize));
    let n = n.ok_or_else(|| IoError::field(path, "dims", format!("{:?} overflows", spec.dims)))?;
    if n == 0 {
        return Err(IoError::field(path, "dims", format!("{:?} has a zero dimension", spec.dims)));
    }
    let sz = spec.ty.size();
    let start = spec.offset as usize;
    let need = n.checked_mul(sz).and_then(|b| b.checked_add(start)).unwrap_or(usize::MAX);
    if bytes.len() < need {
        return Err(IoError::format(
            path,
            bytes.len() as u64,
            format!("truncated: {} samples of {:?} need {} bytes, file has {}", n, spec.ty, need, bytes.len()),
        ));
    }
    let body = &bytes[start..start + n * sz];
    let le = spec.endian == Endian::Little;
    let mut data = Vec::with_capacity(n);
    for s in body.chunks_exact(sz) {
        let mut b = [0u8; 8];
        b[..sz].copy_from_slice(s);
        if !le {
            b[..sz].reverse();
        }
        let v = match spec.ty {
            ScalarType::U8 => b[0] as f32,
            ScalarType::I8 => b[0] as i8 as f32,
            ScalarType::U16 => u16::from_le_bytes([b[0], b[1]]) as f32,
            ScalarType::I16 => i16::from_le_bytes([b[0], b[1]]) as f32,
            ScalarType::U32 => u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f32,
            ScalarType::I32 => i32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f32,
            ScalarType::U64 => u64::from_le_bytes(b) as f32,
            ScalarType::I64 => i64::from_le_bytes(b) as f32,
            ScalarType::F32 => f32::from_le_bytes([b[0], b[1], b[2], b[3]]),
            ScalarType::F64 => f64::from_le_bytes(b) as f32,
        };
        data.push(v);
    }
    Ok(DensityGrid { dims: spec.dims, data })
}

pub fn load_raw(path: &Path, spec: &RawSpec) -> Result<DensityGrid, IoError> {
    decode_raw(path, &read_file(path)?, spec)
}

pub(super) fn header_text<'a>(path: &Path, b: &'a [u8]) -> Result<&'a str, IoError> {
    std::str::from_utf8(b).map_err(|e| IoError::format(path, e.valid_up_to() as u64, "header is not UTF-8 text"))
}

pub(super) fn parse_dims(path: &Path, field: &str, v: &str) -> Result<[u32; 3], IoError> {
    let d: Vec<u32> = v
        .split_whitespace()
        .map(|t| t.parse::<u32>())
        .collect::<Result<_, _>>()
        .map_err(|e| IoError::field(path, field, format!("'{v}': {e}")))?;
    if d.len() != 3 {
        return Err(IoError::field(path, field, format!("'{v}': expected 3 sizes")));
    }
    Ok([d[0], d[1], d[2]])
}

/// Three finite positive numbers (a voxel spacing), separated by spaces.
pub(super) fn parse_spacing(path: &Path, field: &str, v: &str) -> Result<[f64; 3], IoError> {
    let d: Vec<f64> = v
        .split_whitespace()
        .map(|t| t.parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| IoError::field(path, field, format!("'{v}': {e}")))?;
    if d.len() != 3 || d.iter().any(|x| !x.is_finite() || *x <= 0.0) {
        return Err(IoError::field(path, field, format!("'{v}': expected 3 finite positive spacings")));
    }
    Ok([d[0], d[1], d[2]])
}

/// Where a header's samples are: in another file, or in the header file after `offset`.
#[derive(Clone, Debug, PartialEq)]
pub enum SampleSource {
    /// A file named by the header (`ObjectFileName`, NRRD `data file`), resolved against the
    /// header's folder; the field names which header field named it.
    File { path: PathBuf, field: &'static str },
    /// Attached NRRD data (the samples follow the header in the same file).
    Attached,
}

/// How the sample bytes are stored.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Encoding {
    /// As they are; [`RawSpec::offset`] counts from the start of the sample file.
    Raw,
    /// One gzip stream (or several concatenated) starting at byte `start` of the sample file;
    /// [`RawSpec::offset`] (NRRD `byte skip`) counts in the decompressed bytes.
    Gzip { start: u64 },
}

/// Where the voxels are in the scanner's space: per-axis spacing and unit axis directions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VolumeGeometry {
    /// Distance between sample centres along the volume's i, j, k axes (header units, e.g. mm).
    pub spacing: [f64; 3],
    /// Columns: the unit directions of the i, j, k axes in space (NRRD `space directions`,
    /// orthonormalised); identity for `spacings` or `.dat` headers.
    pub axes: DMat3,
    /// NRRD `space origin` (the centre of sample (0,0,0)), when the header gives one.
    pub origin: Option<DVec3>,
}

impl Default for VolumeGeometry {
    fn default() -> Self {
        Self { spacing: [1.0; 3], axes: DMat3::IDENTITY, origin: None }
    }
}

/// A parsed volume header: where the samples are and how to read them.
#[derive(Clone, Debug, PartialEq)]
pub struct VolumeHeader {
    pub source: SampleSource,
    pub spec: RawSpec,
    pub encoding: Encoding,
    pub geometry: VolumeGeometry,
}

pub(super) fn referenced(path: &Path, field: &'static str, written: &str) -> Result<SampleSource, IoError> {
    let p = crate::scene::load::paths::resolve(path, written).map_err(|r| IoError::field(path, field, r))?;
    Ok(SampleSource::File { path: p, field })
}

/// Parses an Inviwo `.dat` header: `ObjectFileName`, `Resolution`, `Format`, optional
/// `ByteOrder` (`LittleEndian`/`BigEndian`), `ByteOffset`, `SliceThickness` (x y z spacing).
pub fn parse_dat(path: &Path, b: &[u8]) -> Result<VolumeHeader, IoError> {
    let text = header_text(path, b)?;
    let mut file = None;
    let mut dims = None;
    let mut ty = None;
    let mut endian = Endian::Little;
    let mut offset = 0u64;
    let mut geometry = VolumeGeometry::default();
    for line in text.lines() {
        let Some((k, v)) = line.split_once(':') else { continue };
        let (k, v) = (k.trim(), v.trim());
        match k.to_ascii_lowercase().as_str() {
            "objectfilename" | "rawfile" => file = Some(v.to_string()),
            "resolution" | "dimensions" => dims = Some(parse_dims(path, k, v)?),
            "format" => ty = Some(ScalarType::parse(v).ok_or_else(|| IoError::field(path, k, format!("unknown type '{v}'")))?),
            "byteorder" => endian = if v.to_ascii_lowercase().starts_with("big") { Endian::Big } else { Endian::Little },
            "byteoffset" => offset = v.parse().map_err(|e| IoError::field(path, k, format!("'{v}': {e}")))?,
            "slicethickness" | "spacing" => geometry.spacing = parse_spacing(path, k, v)?,
            _ => {}
        }
    }
    let file = file.ok_or_else(|| IoError::field(path, "ObjectFileName", "missing"))?;
    let dims = dims.ok_or_else(|| IoError::field(path, "Resolution", "missing"))?;
    let ty = ty.ok_or_else(|| IoError::field(path, "Format", "missing"))?;
    Ok(VolumeHeader {
        source: referenced(path, "ObjectFileName", &file)?,
        spec: RawSpec { dims, ty, endian, offset },
        encoding: Encoding::Raw,
        geometry,
    })
}

/// Decompresses a gzip stream that must hold exactly `expected` bytes. At most `expected + 1`
/// bytes are ever produced (the output grows with the data, nothing is reserved from the
/// header), so a decompression bomb stops at the first byte past what the header describes.
pub fn gunzip_exact(path: &Path, compressed: &[u8], start: u64, expected: usize) -> Result<Vec<u8>, IoError> {
    let mut out = Vec::new();
    let limit = (expected as u64).saturating_add(1);
    let mut dec = flate2::read::MultiGzDecoder::new(compressed).take(limit);
    dec.read_to_end(&mut out)
        .map_err(|e| IoError::format(path, start, format!("gzip data is corrupt or truncated ({e}; {} bytes decompressed before it)", out.len())))?;
    if out.len() > expected {
        return Err(IoError::format(path, start, format!("gzip data decompresses to more than the {expected} bytes the header's sizes and type describe (refused)")));
    }
    if out.len() < expected {
        return Err(IoError::format(path, start, format!("truncated: gzip data decompresses to {} bytes, the header's sizes and type need {expected}", out.len())));
    }
    Ok(out)
}

/// Decodes the samples in `bytes` (a whole sample file) as the header's encoding says.
fn decode_encoded(path: &Path, bytes: &[u8], h: &VolumeHeader) -> Result<DensityGrid, IoError> {
    match h.encoding {
        Encoding::Raw => decode_raw(path, bytes, &h.spec),
        Encoding::Gzip { start } => {
            let n = h.spec.dims.iter().try_fold(1usize, |a, &d| a.checked_mul(d as usize));
            let need = n
                .and_then(|n| n.checked_mul(h.spec.ty.size()))
                .and_then(|b| b.checked_add(h.spec.offset as usize))
                .ok_or_else(|| IoError::field(path, "sizes", format!("{:?} overflows", h.spec.dims)))?;
            let body = bytes.get(start as usize..).ok_or_else(|| IoError::format(path, bytes.len() as u64, "truncated: no gzip data after the header"))?;
            let plain = gunzip_exact(path, body, start, need)?;
            decode_raw(path, &plain, &h.spec)
        }
    }
}

/// Reads the samples a parsed header describes. An error about the referenced sample file
/// names the header file too.
pub fn load_header_samples(path: &Path, header_bytes: &[u8], h: &VolumeHeader) -> Result<DensityGrid, IoError> {
    match &h.source {
        SampleSource::File { path: raw, field } => {
            read_file(raw).and_then(|b| decode_encoded(raw, &b, h)).map_err(|e| e.in_file(path, format!("samples named by `{field}`")))
        }
        SampleSource::Attached => decode_encoded(path, header_bytes, h),
    }
}

/// Inviwo `.dat` (see [`parse_dat`]).
pub fn load_dat(path: &Path) -> Result<DensityGrid, IoError> {
    let b = read_file(path)?;
    load_header_samples(path, &b, &parse_dat(path, &b)?)
}

/// NRRD, attached or detached (see [`parse_nrrd`]).
pub fn load_nrrd(path: &Path) -> Result<DensityGrid, IoError> {
    let b = read_file(path)?;
    load_header_samples(path, &b, &parse_nrrd(path, &b)?)
}

/// [`load_volume`] refusing, before reading any sample, a grid with a side above `max_side`
/// or more than `max_voxels` samples (the header field `dims`/`sizes` is named).
pub fn load_volume_checked(path: &Path, max_side: u32, max_voxels: u64) -> Result<DensityGrid, IoError> {
    load_volume_with_geometry(path, max_side, max_voxels).map(|(g, _)| g)
}

/// [`load_volume_checked`] also returning the header's spacing and axes.
pub fn load_volume_with_geometry(path: &Path, max_side: u32, max_voxels: u64) -> Result<(DensityGrid, VolumeGeometry), IoError> {
    let b = read_file(path)?;
    let h = match ext(path).as_deref() {
        Some("dat") => parse_dat(path, &b)?,
        Some("nrrd") | Some("nhdr") => parse_nrrd(path, &b)?,
        _ => return Err(unknown_header(path)),
    };
    let d = h.spec.dims;
    let field = if ext(path).as_deref() == Some("dat") { "Resolution" } else { "sizes" };
    let total = d.iter().map(|&s| s as u64).product::<u64>();
    if d.iter().any(|&s| s == 0 || s > max_side) || total > max_voxels {
        return Err(IoError::field(
            path,
            field,
            format!("{}x{}x{} is outside 1..={max_side} per side or above {max_voxels} voxels", d[0], d[1], d[2]),
        ));
    }
    Ok((load_header_samples(path, &b, &h)?, h.geometry))
}

fn ext(path: &Path) -> Option<String> {
    path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase())
}

fn unknown_header(path: &Path) -> IoError {
    IoError::other(path, "unknown volume header (expected .dat, .nrrd or .nhdr; use load_raw with a RawSpec)")
}

/// Writes a density grid as raw samples plus an NRRD detached header (`F.nhdr` next to `F.raw`).
pub fn save_raw_u8(path: &Path, grid: &DensityGrid) -> Result<(), IoError> {
    let bytes: Vec<u8> = grid.data.iter().map(|&v| v.clamp(0.0, 255.0) as u8).collect();
    super::write_file(path, &bytes)
}

/// Loads `.dat` (Inviwo) or `.nrrd`/`.nhdr` by extension.
pub fn load_volume(path: &Path) -> Result<DensityGrid, IoError> {
    match ext(path).as_deref() {
        Some("dat") => load_dat(path),
        Some("nrrd") | Some("nhdr") => load_nrrd(path),
        _ => Err(unknown_header(path)),
    }
}

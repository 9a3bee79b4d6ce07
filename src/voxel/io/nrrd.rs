//! NRRD headers (teem.sourceforge.net/nrrd/format.html): `type` (every scalar type and alias),
//! `dimension: 3`, `sizes`, `endian`, `encoding` (`raw`, `gzip`/`gz`), `byte skip`, `data file`
//! (detached), and the geometry fields `spacings`, `space directions`, `space origin`.

use std::path::Path;

use glam::{DMat3, DVec3};

use super::raw::{header_text, parse_dims, parse_spacing, referenced, Encoding, Endian, RawSpec, SampleSource, ScalarType, VolumeGeometry, VolumeHeader};
use super::IoError;

/// Byte offset just past the header (the first empty line), or the file length.
fn header_end(b: &[u8]) -> usize {
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'\n' {
            if b.get(i + 1) == Some(&b'\n') {
                return i + 2;
            }
            if b.get(i + 1) == Some(&b'\r') && b.get(i + 2) == Some(&b'\n') {
                return i + 3;
            }
        }
        i += 1;
    }
    b.len()
}

/// `(x,y,z)`: one vector of `space origin` / `space directions`.
fn parse_vector(path: &Path, field: &str, v: &str) -> Result<DVec3, IoError> {
    let bad = || IoError::field(path, field, format!("'{v}': expected a vector (x,y,z) of finite numbers"));
    let inner = v.trim().strip_prefix('(').and_then(|s| s.strip_suffix(')')).ok_or_else(bad)?;
    let c: Vec<f64> = inner.split(',').map(|t| t.trim().parse::<f64>()).collect::<Result<_, _>>().map_err(|_| bad())?;
    if c.len() != 3 || c.iter().any(|x| !x.is_finite()) {
        return Err(bad());
    }
    Ok(DVec3::new(c[0], c[1], c[2]))
}

/// `space directions: (a,b,c) (d,e,f) (g,h,i)` → spacing (vector lengths) and unit axes
/// (Gram–Schmidt orthonormalised, keeping the first axis; a sheared grid is drawn unsheared).
fn parse_directions(path: &Path, v: &str) -> Result<([f64; 3], DMat3), IoError> {
    let field = "space directions";
    let mut vecs = Vec::new();
    for part in v.split(')').map(str::trim).filter(|s| !s.is_empty()) {
        if part == "none" {
            return Err(IoError::field(path, field, "'none' axis: only 3 spatial axes are supported"));
        }
        vecs.push(parse_vector(path, field, &format!("{part})"))?);
    }
    if vecs.len() != 3 {
        return Err(IoError::field(path, field, format!("'{v}': expected 3 vectors, found {}", vecs.len())));
    }
    let spacing = [vecs[0].length(), vecs[1].length(), vecs[2].length()];
    if spacing.iter().any(|s| !(*s > 1e-12) || !s.is_finite()) {
        return Err(IoError::field(path, field, format!("'{v}': an axis has zero length")));
    }
    let a = vecs[0] / spacing[0];
    let b = vecs[1] - a * vecs[1].dot(a);
    let b = b.try_normalize().ok_or_else(|| IoError::field(path, field, format!("'{v}': axes are parallel")))?;
    let c = vecs[2] - a * vecs[2].dot(a) - b * vecs[2].dot(b);
    let c = c.try_normalize().ok_or_else(|| IoError::field(path, field, format!("'{v}': axes are coplanar")))?;
    Ok((spacing, DMat3::from_cols(a, b, c)))
}

/// Parses an NRRD header (`NRRD000x` magic); without `data file` the data follows the blank line
/// (for `raw` the spec's offset then counts from the start of the file; for `gzip` the
/// compressed stream starts there and `byte skip` counts in the decompressed bytes).
pub fn parse_nrrd(path: &Path, b: &[u8]) -> Result<VolumeHeader, IoError> {
    if !b.starts_with(b"NRRD") {
        return Err(IoError::format(path, 0, "missing NRRD magic"));
    }
    let header_end = header_end(b);
    let text = header_text(path, &b[..header_end])?;
    let (mut ty, mut dims, mut endian, mut skip, mut datafile, mut dimension) = (None, None, Endian::Little, 0u64, None, None);
    let mut gzip = false;
    let mut geometry = VolumeGeometry::default();
    let mut have_directions = false;
    for line in text.lines().skip(1) {
        if line.starts_with('#') {
            continue;
        }
        let Some((k, v)) = line.split_once(':') else { continue };
        if v.starts_with('=') {
            continue; // `key:=value` lines are free-form key/value pairs, not fields
        }
        let v = v.trim();
        match k.trim().to_ascii_lowercase().as_str() {
            "type" => {
                ty = Some(ScalarType::parse(v).ok_or_else(|| IoError::field(path, "type", format!("unknown or unsupported type '{v}'")))?)
            }
            "dimension" => dimension = Some(v.to_string()),
            "sizes" => dims = Some(parse_dims(path, "sizes", v)?),
            "endian" => {
                endian = match v {
                    "big" => Endian::Big,
                    "little" => Endian::Little,
                    _ => return Err(IoError::field(path, "endian", format!("'{v}' (expected little or big)"))),
                }
            }
            "encoding" => match v {
                "raw" => gzip = false,
                "gzip" | "gz" => gzip = true,
                _ => return Err(IoError::field(path, "encoding", format!("'{v}' not supported (only raw, gzip/gz)"))),
            },
            "line skip" | "lineskip" if v != "0" => {
                return Err(IoError::field(path, "line skip", format!("'{v}' not supported (only 0)")));
            }
            "byte skip" | "byteskip" => {
                skip = v.parse().map_err(|e| IoError::field(path, "byte skip", format!("'{v}': {e} (-1 is not supported)")))?
            }
            "data file" | "datafile" => datafile = Some(v.to_string()),
            "spacings" if !have_directions => geometry.spacing = parse_spacing(path, "spacings", v)?,
            "space directions" => {
                let (spacing, axes) = parse_directions(path, v)?;
                geometry.spacing = spacing;
                geometry.axes = axes;
                have_directions = true;
            }
            "space origin" => geometry.origin = Some(parse_vector(path, "space origin", v)?),
            _ => {}
        }
    }
    if dimension.as_deref() != Some("3") {
        return Err(IoError::field(path, "dimension", format!("{dimension:?}: only 3 is supported")));
    }
    let ty = ty.ok_or_else(|| IoError::field(path, "type", "missing"))?;
    let dims = dims.ok_or_else(|| IoError::field(path, "sizes", "missing"))?;
    let (source, start) = match datafile {
        Some(f) => (referenced(path, "data file", &f)?, 0u64),
        None => (SampleSource::Attached, header_end as u64),
    };
    let (encoding, offset) = if gzip {
        (Encoding::Gzip { start }, skip)
    } else {
        (Encoding::Raw, start.checked_add(skip).ok_or_else(|| IoError::field(path, "byte skip", format!("{skip} overflows")))?)
    };
    Ok(VolumeHeader { source, spec: RawSpec { dims, ty, endian, offset }, encoding, geometry })
}

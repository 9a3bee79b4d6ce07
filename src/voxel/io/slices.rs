//! Slice stacks: a folder of PNG or TIFF images, one z slice each, as a scalar volume. Files are
//! taken in natural name order (`img2` before `img10`); every slice must have the first one's
//! size and pixel layout (8- or 16-bit grey). Image rows run top to bottom, so row 0 becomes the
//! volume's top (largest y).

use std::cmp::Ordering;
use std::path::{Path, PathBuf};

use super::IoError;
use crate::voxel::grid::DensityGrid;

/// Whether `path` is an image a slice stack may hold (by extension).
pub fn is_slice_image(path: &Path) -> bool {
    matches!(
        path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref(),
        Some("png") | Some("tif") | Some("tiff")
    )
}

/// Natural order: runs of digits compare as numbers (`img2` < `img10`), the rest by character
/// (case-insensitively, then exactly, so the order is total).
pub fn natural_cmp(a: &str, b: &str) -> Ordering {
    let (mut x, mut y) = (a.as_bytes(), b.as_bytes());
    loop {
        match (x.first(), y.first()) {
            (None, None) => return a.cmp(b),
            (None, _) => return Ordering::Less,
            (_, None) => return Ordering::Greater,
            (Some(c), Some(d)) if c.is_ascii_digit() && d.is_ascii_digit() => {
                let nx = x.iter().take_while(|c| c.is_ascii_digit()).count();
                let ny = y.iter().take_while(|c| c.is_ascii_digit()).count();
                let (dx, dy) = (&x[..nx], &y[..ny]);
                // compare digit runs as numbers without parsing (any length): strip zeros, then
                // longer is larger, then lexicographic
                let tx = &dx[dx.iter().take_while(|&&c| c == b'0').count()..];
                let ty = &dy[dy.iter().take_while(|&&c| c == b'0').count()..];
                let o = tx.len().cmp(&ty.len()).then_with(|| tx.cmp(ty));
                if o != Ordering::Equal {
                    return o;
                }
                x = &x[nx..];
                y = &y[ny..];
            }
            (Some(c), Some(d)) => {
                let o = c.to_ascii_lowercase().cmp(&d.to_ascii_lowercase());
                if o != Ordering::Equal {
                    return o;
                }
                x = &x[1..];
                y = &y[1..];
            }
        }
    }
}

/// The slice images in `dir`, in natural order.
pub fn list_slices(dir: &Path) -> Result<Vec<PathBuf>, IoError> {
    let rd = std::fs::read_dir(dir).map_err(|e| IoError::Io { path: dir.to_path_buf(), source: e })?;
    let mut files: Vec<PathBuf> = rd.flatten().map(|e| e.path()).filter(|p| p.is_file() && is_slice_image(p)).collect();
    files.sort_by(|a, b| {
        let n = |p: &PathBuf| p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        natural_cmp(&n(a), &n(b))
    });
    Ok(files)
}

fn decode_error(file: &Path, e: image::ImageError) -> IoError {
    IoError::other(file, format!("cannot decode slice: {e}"))
}

/// One decoded slice: its size, pixel layout and grey values (rows bottom to top, y up).
#[derive(Clone, Debug, PartialEq)]
pub struct Slice {
    pub width: u32,
    pub height: u32,
    pub color: image::ColorType,
    pub values: Vec<f32>,
}

fn reader(bytes: &[u8]) -> Result<image::ImageReader<std::io::Cursor<&[u8]>>, std::io::Error> {
    let mut r = image::ImageReader::new(std::io::Cursor::new(bytes)).with_guessed_format()?;
    r.limits(crate::scene::load::texture_limits());
    Ok(r)
}

/// The size of an encoded slice, read from its header only.
pub fn slice_dimensions(path: &Path, bytes: &[u8]) -> Result<(u32, u32), IoError> {
    let r = reader(bytes).map_err(|e| IoError::Io { path: path.to_path_buf(), source: e })?;
    r.into_dimensions().map_err(|e| decode_error(path, e))
}

/// Decodes one encoded PNG or TIFF slice (8- or 16-bit grey, within the texture decoder
/// limits). `path` names the source in errors.
pub fn decode_slice(path: &Path, bytes: &[u8]) -> Result<Slice, IoError> {
    let img = reader(bytes).map_err(|e| IoError::Io { path: path.to_path_buf(), source: e })?.decode().map_err(|e| decode_error(path, e))?;
    let (width, height, color) = (img.width(), img.height(), img.color());
    if width == 0 || height == 0 {
        return Err(IoError::other(path, "slice has zero size"));
    }
    let mut values = vec![0f32; width as usize * height as usize];
    match img {
        image::DynamicImage::ImageLuma8(g) => flip_rows(&mut values, g.as_raw().as_slice(), width, |v| v as f32),
        image::DynamicImage::ImageLuma16(g) => flip_rows(&mut values, g.as_raw().as_slice(), width, |v| v as f32),
        _ => return Err(IoError::other(path, format!("slice pixels are {color:?}; only 8- or 16-bit grey (L8, L16) slices are supported"))),
    }
    Ok(Slice { width, height, color, values })
}

/// Loads a slice stack, refusing (before decoding any pixels) a stack with a side above
/// `max_side` or more than `max_voxels` voxels. Errors name the folder and the file at fault.
pub fn load_slice_stack(dir: &Path, max_side: u32, max_voxels: u64) -> Result<DensityGrid, IoError> {
    let files = list_slices(dir)?;
    let Some(first) = files.first() else {
        return Err(IoError::other(dir, "folder holds no .png, .tif or .tiff slices"));
    };
    let read = |z: usize, f: &Path| super::read_file(f).map_err(|e| e.in_file(dir, format!("slice {z}")));
    let (w, h) = slice_dimensions(first, &read(0, first)?).map_err(|e| e.in_file(dir, "slice 0"))?;
    let n = files.len() as u64;
    let total = w as u64 * h as u64 * n;
    if w == 0 || h == 0 || w > max_side || h > max_side || n > max_side as u64 || total > max_voxels {
        return Err(IoError::other(
            dir,
            format!("slice stack {w}x{h}x{n} is outside 1..={max_side} per side or above {max_voxels} voxels"),
        ));
    }
    let mut data = vec![0f32; total as usize];
    let mut layout = None;
    let plane = (w * h) as usize;
    for (z, f) in files.iter().enumerate() {
        let wrap = |e: IoError| e.in_file(dir, format!("slice {z}"));
        let bytes = read(z, f)?;
        // the size first (from the header), so a mismatched slice is not decoded at all
        let (sw, sh) = slice_dimensions(f, &bytes).map_err(wrap)?;
        if (sw, sh) != (w, h) {
            return Err(wrap(IoError::other(f, format!("slice is {sw}x{sh}, the first slice ({}) is {w}x{h}", name(first)))));
        }
        let s = decode_slice(f, &bytes).map_err(wrap)?;
        match layout {
            None => layout = Some(s.color),
            Some(l) if l != s.color => {
                return Err(wrap(IoError::other(f, format!("slice pixels are {:?}, the first slice ({}) has {l:?}", s.color, name(first)))));
            }
            _ => {}
        }
        data[z * plane..(z + 1) * plane].copy_from_slice(&s.values);
    }
    Ok(DensityGrid { dims: [w, h, n as u32], data })
}

fn name(p: &Path) -> String {
    p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default()
}

/// Copies an image (rows top to bottom) into a slice with y up.
fn flip_rows<T: Copy>(out: &mut [f32], src: &[T], w: u32, f: impl Fn(T) -> f32) {
    let w = w as usize;
    let h = out.len() / w;
    for (row, line) in src.chunks_exact(w).enumerate() {
        let y = h - 1 - row;
        for (x, &v) in line.iter().enumerate() {
            out[y * w + x] = f(v);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::natural_cmp;
    use std::cmp::Ordering;

    #[test]
    fn natural_order_compares_digit_runs_as_numbers() {
        let mut v = vec!["img10.png", "img2.png", "img1.png", "IMG3.png", "img02.png", "a.png"];
        v.sort_by(|a, b| natural_cmp(a, b));
        assert_eq!(v, ["a.png", "img1.png", "img02.png", "img2.png", "IMG3.png", "img10.png"]);
        assert_eq!(natural_cmp("s99999999999999999999999", "s100000000000000000000000"), Ordering::Less);
    }
}

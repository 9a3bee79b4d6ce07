//! The transfer-function file (JSON):
//!
//! ```json
//! { "range": [0.0, 1.0],
//!   "colors": [[0.0, 0.0, 0.0, 0.3], [1.0, 1.0, 0.9, 0.2]],
//!   "opacity": [[0.1, 0.0], [0.4, 0.6], [1.0, 0.9]] }
//! ```
//!
//! `range`: the data values (normalised 0..1 units) the function spans, also its default
//! window (optional, default [0, 1]). `colors`: `[value, r, g, b]` points, sRGB 0..1 unless
//! `"color_space": "linear"` (then linear, HDR allowed); or `"colormap": "<name>"` (a built-in
//! map spread over `range`) instead of `colors`. `opacity`: `[value, opacity]` points, opacity
//! per voxel of travel 0..1. Points are sorted by value. Errors name the file and the field.
#![deny(unsafe_code)]
use super::{srgb_to_linear, ColorPoint, Colormap, OpacityPoint, TransferFunction};
use crate::scene::LoadError;
use serde_json::Value;
use std::path::Path;

/// Largest accepted number of points per list.
pub const MAX_POINTS: usize = 4096;

pub fn load_transfer_function(path: &Path) -> Result<TransferFunction, LoadError> {
    if !path.is_file() {
        return Err(LoadError::NotFound { path: path.into() });
    }
    let text = std::fs::read_to_string(path).map_err(|e| LoadError::Io { path: path.into(), source: e })?;
    parse_transfer_function(&text).map_err(|reason| LoadError::Malformed { path: path.into(), reason: format!("transfer function: {reason}") })
}

/// Parses the file's text; the error names the field.
pub fn parse_transfer_function(text: &str) -> Result<TransferFunction, String> {
    let v: Value = serde_json::from_str(text).map_err(|e| format!("not JSON: {e}"))?;
    let obj = v.as_object().ok_or("expected a JSON object with 'colors' (or 'colormap') and 'opacity'")?;
    for k in obj.keys() {
        if !matches!(k.as_str(), "range" | "colors" | "colormap" | "color_space" | "opacity" | "comment") {
            return Err(format!("unknown field '{k}' (fields: range, colors, colormap, color_space, opacity, comment)"));
        }
    }
    let range = match obj.get("range") {
        None => (0.0, 1.0),
        Some(r) => {
            let r = numbers(r, 2).map_err(|e| format!("field 'range': {e}"))?;
            if r[1] <= r[0] {
                return Err(format!("field 'range': [{}, {}] must rise (low < high)", r[0], r[1]));
            }
            (r[0], r[1])
        }
    };
    let linear = match obj.get("color_space").map(|c| c.as_str()) {
        None | Some(Some("srgb")) => false,
        Some(Some("linear")) => true,
        Some(_) => return Err("field 'color_space': expected \"srgb\" or \"linear\"".into()),
    };
    let colors = match (obj.get("colors"), obj.get("colormap")) {
        (Some(_), Some(_)) => return Err("fields 'colors' and 'colormap' exclude each other".into()),
        (None, None) => return Err("missing field 'colors' (or 'colormap')".into()),
        (None, Some(m)) => {
            let name = m.as_str().ok_or("field 'colormap': expected a name")?;
            Colormap::parse(name).map_err(|e| format!("field 'colormap': {e}"))?.color_points(range.0, range.1)
        }
        (Some(c), None) => points(c, "colors", 4)?
            .into_iter()
            .map(|p| ColorPoint { value: p[0], rgb: [p[1], p[2], p[3]].map(|c| if linear { c } else { srgb_to_linear(c) }) })
            .collect(),
    };
    if !linear && obj.get("colors").is_some() {
        if let Some((i, _)) = colors.iter().enumerate().find(|(_, c)| c.rgb.iter().any(|&x| !(0.0..=1.0).contains(&x))) {
            return Err(format!("field 'colors[{i}]': sRGB components must be in 0..1 (use \"color_space\": \"linear\" for HDR)"));
        }
    }
    let opacity: Vec<OpacityPoint> = points(obj.get("opacity").ok_or("missing field 'opacity'")?, "opacity", 2)?
        .into_iter()
        .map(|p| OpacityPoint { value: p[0], opacity: p[1] })
        .collect();
    if let Some((i, p)) = opacity.iter().enumerate().find(|(_, p)| !(0.0..=1.0).contains(&p.opacity)) {
        return Err(format!("field 'opacity[{i}]': opacity {} outside 0..1", p.opacity));
    }
    Ok(TransferFunction { range, colors, opacity })
}

/// `n` finite numbers.
fn numbers(v: &Value, n: usize) -> Result<Vec<f32>, String> {
    let a = v.as_array().filter(|a| a.len() == n).ok_or_else(|| format!("expected an array of {n} numbers"))?;
    a.iter()
        .map(|x| x.as_f64().filter(|x| x.is_finite() && x.abs() < 1e30).map(|x| x as f32).ok_or_else(|| format!("expected {n} finite numbers, found {x}")))
        .collect()
}

/// A non-empty list of points of `n` numbers each, sorted by their first (the value).
fn points(v: &Value, field: &str, n: usize) -> Result<Vec<Vec<f32>>, String> {
    let a = v.as_array().ok_or_else(|| format!("field '{field}': expected an array of points"))?;
    if a.is_empty() || a.len() > MAX_POINTS {
        return Err(format!("field '{field}': {} points, expected 1..={MAX_POINTS}", a.len()));
    }
    let pts = a.iter().enumerate().map(|(i, p)| numbers(p, n).map_err(|e| format!("field '{field}[{i}]': {e}"))).collect::<Result<Vec<_>, _>>()?;
    if let Some(i) = (1..pts.len()).find(|&i| pts[i][0] < pts[i - 1][0]) {
        return Err(format!("field '{field}[{i}]': value {} is below the previous point's {} (points are sorted by value)", pts[i][0], pts[i - 1][0]));
    }
    Ok(pts)
}

/// The file text of `tf` (linear colours; `parse_transfer_function` reads it back).
pub fn to_json(tf: &TransferFunction) -> String {
    let colors: Vec<Value> = tf.colors.iter().map(|c| serde_json::json!([c.value, c.rgb[0], c.rgb[1], c.rgb[2]])).collect();
    let opacity: Vec<Value> = tf.opacity.iter().map(|p| serde_json::json!([p.value, p.opacity])).collect();
    let v = serde_json::json!({ "range": [tf.range.0, tf.range.1], "color_space": "linear", "colors": colors, "opacity": opacity });
    serde_json::to_string_pretty(&v).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_through_the_file() {
        let tf = TransferFunction {
            range: (0.1, 0.9),
            colors: vec![ColorPoint { value: 0.1, rgb: [0.0, 0.25, 2.0] }, ColorPoint { value: 0.9, rgb: [1.0, 0.5, 0.0] }],
            opacity: vec![OpacityPoint { value: 0.2, opacity: 0.0 }, OpacityPoint { value: 0.5, opacity: 0.75 }],
        };
        let dir = std::env::temp_dir().join(format!("voxen-tf-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let p = dir.join("roundtrip.json");
        std::fs::write(&p, to_json(&tf)).expect("write");
        assert_eq!(load_transfer_function(&p).expect("load"), tf);
        // sRGB colours are converted; a colour map spreads over the range.
        let s = parse_transfer_function(r#"{"colors": [[0, 0.5, 0.5, 0.5]], "opacity": [[0, 1]]}"#).expect("srgb");
        assert!((s.colors[0].rgb[0] - srgb_to_linear(0.5)).abs() < 1e-6 && s.range == (0.0, 1.0));
        let m = parse_transfer_function(r#"{"range": [0.2, 0.4], "colormap": "magma", "opacity": [[0, 1]]}"#).expect("map");
        assert!(m.colors.len() == 256 && (m.colors[255].value - 0.4).abs() < 1e-6);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn bad_files_name_the_file_and_field() {
        let cases = [
            (r#"{"colors": [[0, 1, 1, 1]]}"#, "'opacity'"),
            (r#"{"opacity": [[0, 1]]}"#, "'colors'"),
            (r#"{"colors": [[0, 1, 1]], "opacity": [[0, 1]]}"#, "'colors[0]'"),
            (r#"{"colors": [[0, 1, 1, 1]], "opacity": [[0, 1], [0.5, 2]]}"#, "'opacity[1]'"),
            (r#"{"colors": [[0.5, 1, 1, 1], [0.2, 0, 0, 0]], "opacity": [[0, 1]]}"#, "'colors[1]'"),
            (r#"{"range": [1, 0], "colors": [[0, 1, 1, 1]], "opacity": [[0, 1]]}"#, "'range'"),
            (r#"{"colormap": "jet", "opacity": [[0, 1]]}"#, "'colormap'"),
            (r#"{"colors": [[0, 2, 1, 1]], "opacity": [[0, 1]]}"#, "'colors[0]'"),
            (r#"{"colours": [], "opacity": [[0, 1]]}"#, "'colours'"),
            (r#"{"colors": [], "opacity": [[0, 1]]}"#, "'colors'"),
            (r#"[1, 2]"#, "JSON object"),
            (r#"{"colors": "#, "not JSON"),
        ];
        let dir = std::env::temp_dir().join(format!("voxen-tf-bad-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        for (i, (text, field)) in cases.iter().enumerate() {
            let p = dir.join(format!("bad{i}.json"));
            std::fs::write(&p, text).expect("write");
            let e = load_transfer_function(&p).expect_err(text).to_string();
            assert!(e.contains(&format!("bad{i}.json")) && e.contains(field), "{text}: {e}");
        }
        let missing = load_transfer_function(&dir.join("nope.json")).expect_err("missing");
        assert!(matches!(missing, LoadError::NotFound { .. }) && missing.to_string().contains("nope.json"));
        let _ = std::fs::remove_dir_all(&dir);
    }
}

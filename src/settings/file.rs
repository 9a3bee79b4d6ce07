//! Render settings as a human-readable TOML file (`voxen settings --print`, `--settings FILE`,
//! the viewer's Save / Load and the presets under `assets/presets/`). Every settings struct is
//! `#[serde(default, deny_unknown_fields)]`: a missing key keeps its default, an unknown key is an
//! error naming it, and every number is checked against `ranges::KNOBS`.
#![deny(unsafe_code)]
use super::ranges::{describe, knob};
use super::{Quality, RenderSettings};
use std::path::{Path, PathBuf};

/// A settings file that cannot be used (the CLI exits 2 on it).
#[derive(Debug, thiserror::Error)]
pub enum SettingsFileError {
    #[error("{}: {source}", path.display())]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{}: {message}", path.display())]
    Parse { path: PathBuf, message: String },
    #[error("{}: {key} = {value}: {reason}", path.display())]
    Invalid { path: PathBuf, key: String, value: String, reason: String },
}

/// The header of every printed file (kept short: the file itself is the documentation of keys).
fn header(q: Option<Quality>) -> String {
    let what = q.map(|q| format!("the '{}' quality preset", q.name())).unwrap_or_else(|| "the defaults".into());
    format!("# voxen render settings: {what} (`voxen settings --print`). Missing keys keep their defaults.\n")
}

/// The settings as TOML text, with a header comment naming the preset (`None`: the defaults).
pub fn to_toml(s: &RenderSettings, preset: Option<Quality>) -> String {
    // Serialization of these plain structs cannot fail (no maps with non-string keys).
    let body = toml::to_string(s).unwrap_or_else(|e| format!("# serialization failed: {e}\n"));
    format!("{}{body}", header(preset))
}

/// `voxen settings --print [--quality P]`.
pub fn print_preset(q: Option<Quality>) -> String {
    to_toml(&q.map(RenderSettings::preset).unwrap_or_default(), q)
}

/// Parses and validates settings text (`path` names the source in errors).
pub fn parse(text: &str, path: &Path) -> Result<RenderSettings, SettingsFileError> {
    let s: RenderSettings = toml::from_str(text).map_err(|e| SettingsFileError::Parse { path: path.into(), message: parse_message(text, &e) })?;
    validate(&s).map_err(|(key, value, reason)| SettingsFileError::Invalid { path: path.into(), key, value, reason })?;
    Ok(s)
}

pub fn load(path: &Path) -> Result<RenderSettings, SettingsFileError> {
    let text = std::fs::read_to_string(path).map_err(|source| SettingsFileError::Io { path: path.into(), source })?;
    parse(&text, path)
}

pub fn save(s: &RenderSettings, path: &Path) -> Result<(), SettingsFileError> {
    std::fs::write(path, to_toml(s, None)).map_err(|source| SettingsFileError::Io { path: path.into(), source })
}

/// toml's message, led by the dotted key it is about (the table header above the error plus
/// the key at the error), e.g. `ssao.sampels: unknown field ...`.
fn parse_message(text: &str, e: &toml::de::Error) -> String {
    let msg = e.message().trim().to_string();
    let Some(span) = e.span() else { return msg };
    let before = &text[..span.start.min(text.len())];
    let table = before.lines().rev().map(str::trim).find(|l| l.starts_with('[')).map(|l| l.trim_matches(|c| c == '[' || c == ']').trim().to_string());
    // The span is the key (unknown field) or the value after `key =` (wrong type, bad name).
    let line_start = before.rfind('\n').map(|i| i + 1).unwrap_or(0);
    let key = match before[line_start..].split_once('=') {
        Some((k, _)) => Some(k.trim().to_string()),
        None => text.get(span.clone()).map(|k| k.trim().trim_matches('"').to_string()),
    }
    .filter(|k| !k.is_empty() && !k.contains('\n'));
    let line = before.matches('\n').count() + 1;
    let name = match (table, key) {
        (Some(t), Some(k)) if !k.starts_with('[') => format!("{t}.{k}"),
        (Some(t), _) => t,
        (None, Some(k)) => k,
        (None, None) => String::new(),
    };
    if name.is_empty() {
        format!("line {line}: {msg}")
    } else {
        format!("{name} (line {line}): {msg}")
    }
}

/// Every numeric value within its `ranges::KNOBS` range and finite, plus the cross-field rules.
/// Err: (key, value, reason).
pub fn validate(s: &RenderSettings) -> Result<(), (String, String, String)> {
    let value = toml::Table::try_from(s).map_err(|e| (String::new(), String::new(), e.to_string()))?;
    walk(&value, "")?;
    let rule = |ok: bool, key: &str, v: String, why: &str| if ok { Ok(()) } else { Err((key.to_string(), v, why.to_string())) };
    rule(s.parallax.min_steps <= s.parallax.max_steps, "parallax.min_steps", s.parallax.min_steps.to_string(), "must be <= parallax.max_steps")?;
    rule(s.auto_exposure.min_exposure <= s.auto_exposure.max_exposure, "auto_exposure.min_exposure", s.auto_exposure.min_exposure.to_string(), "must be <= auto_exposure.max_exposure")?;
    rule(s.voxel.ramp_start <= s.voxel.ramp_end, "voxel.ramp_start", s.voxel.ramp_start.to_string(), "must be <= voxel.ramp_end")?;
    Ok(())
}

fn walk(t: &toml::Table, prefix: &str) -> Result<(), (String, String, String)> {
    for (k, v) in t {
        let key = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
        match v {
            toml::Value::Table(t) => walk(t, &key)?,
            toml::Value::Array(a) => {
                for (i, x) in a.iter().enumerate() {
                    check(&key, &format!("{key}[{i}]"), x)?;
                }
            }
            x => check(&key, &key, x)?,
        }
    }
    Ok(())
}

fn check(key: &str, shown: &str, v: &toml::Value) -> Result<(), (String, String, String)> {
    let x = match v {
        toml::Value::Integer(i) => *i as f64,
        toml::Value::Float(f) => *f,
        _ => return Ok(()),
    };
    let Some(r) = knob(key) else { return Ok(()) };
    if !x.is_finite() || x < r.min || x > r.max {
        return Err((shown.to_string(), v.to_string(), describe(r)));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p() -> &'static Path {
        Path::new("test.toml")
    }

    #[test]
    fn every_preset_round_trips() {
        for q in Quality::ALL {
            let s = RenderSettings::preset(q);
            assert_eq!(parse(&to_toml(&s, Some(q)), p()).unwrap(), s, "{}", q.name());
        }
        let all = RenderSettings::all_effects();
        assert_eq!(parse(&to_toml(&all, None), p()).unwrap(), all);
    }

    #[test]
    fn missing_keys_keep_defaults() {
        let s = parse("[ssao]\nsamples = 7\n", p()).unwrap();
        assert_eq!(s.ssao.samples, 7);
        assert_eq!(RenderSettings { ssao: crate::settings::SsaoSettings { samples: 7, ..Default::default() }, ..Default::default() }, s);
    }

    #[test]
    fn unknown_key_in_any_table_is_named() {
        // Every table of the serialized defaults refuses an extra key: a settings struct
        // without deny_unknown_fields fails here.
        let text = to_toml(&RenderSettings::all_effects(), None);
        let doc: toml::Table = toml::from_str(&text).unwrap();
        let mut tables = vec![String::new()];
        fn collect(t: &toml::Table, prefix: &str, out: &mut Vec<String>) {
            for (k, v) in t {
                if let toml::Value::Table(t) = v {
                    let key = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
                    out.push(key.clone());
                    collect(t, &key, out);
                }
            }
        }
        collect(&doc, "", &mut tables);
        assert!(tables.len() > 15, "{tables:?}");
        for t in &tables {
            let extra = if t.is_empty() { "bogus_key = 1\n".to_string() } else { format!("[{t}]\nbogus_key = 1\n") };
            let e = parse(&extra, p()).expect_err(t).to_string();
            assert!(e.contains("bogus_key") && e.contains("test.toml"), "{t}: {e}");
        }
    }

    #[test]
    fn out_of_range_names_key_and_range() {
        let e = parse("[ssao]\nsamples = 0\n", p()).unwrap_err().to_string();
        assert_eq!(e, "test.toml: ssao.samples = 0: must be 1..=32");
        let e = parse("[bloom]\nweights = [0.2, 2.0, 0.1]\n", p()).unwrap_err().to_string();
        assert!(e.contains("bloom.weights[1] = 2.0"), "{e}");
        let e = parse("[tonemap]\nexposure = nan\n", p()).unwrap_err().to_string();
        assert!(e.contains("tonemap.exposure"), "{e}");
        let e = parse("[parallax]\nmin_steps = 40\nmax_steps = 20\n", p()).unwrap_err().to_string();
        assert!(e.contains("parallax.min_steps = 40: must be <= parallax.max_steps"), "{e}");
    }

    #[test]
    fn wrong_types_and_enum_names_are_named() {
        let e = parse("[ssao]\nsamples = \"many\"\n", p()).unwrap_err().to_string();
        assert!(e.contains("ssao.samples"), "{e}");
        let e = parse("view = \"nrmal\"\n", p()).unwrap_err().to_string();
        assert!(e.contains("unknown view 'nrmal'"), "{e}");
        assert_eq!(parse("view = \"normal\"\n", p()).unwrap().view, crate::settings::View::Xray(crate::settings::DebugChannel::Normal));
    }

    #[test]
    fn every_numeric_key_has_a_knob() {
        let mut s = RenderSettings::all_effects();
        s.voxel.window = Some(crate::scene::transfer::Window { width: 0.5, level: 0.5 });
        s.voxel.clip.plane = Some([1.0, 0.0, 0.0, 0.5]);
        let doc = toml::Table::try_from(&s).unwrap();
        fn leaves(t: &toml::Table, prefix: &str, out: &mut Vec<String>) {
            for (k, v) in t {
                let key = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
                match v {
                    toml::Value::Table(t) => leaves(t, &key, out),
                    toml::Value::Integer(_) | toml::Value::Float(_) => out.push(key),
                    toml::Value::Array(a) if a.iter().all(|x| x.is_float() || x.is_integer()) => out.push(key),
                    _ => {}
                }
            }
        }
        let mut keys = Vec::new();
        leaves(&doc, "", &mut keys);
        let missing: Vec<&String> = keys.iter().filter(|k| knob(k).is_none()).collect();
        assert!(missing.is_empty(), "numeric settings without a range in ranges::KNOBS: {missing:?}");
        // And no knob names a key that does not exist.
        let stale: Vec<&str> = super::super::ranges::KNOBS.iter().map(|k| k.key).filter(|k| !keys.iter().any(|x| x == k)).collect();
        assert!(stale.is_empty(), "knobs without a setting: {stale:?}");
    }
}

//! Settings persistence (issue 13 item 3): `voxen settings --print`, the shipped presets, and
//! `--settings FILE` on render / view / bench (bad files exit 2 naming the file and the key).
mod common;
use std::path::Path;
use std::process::{Command, Output};
use voxen::settings::{file, Quality, RenderSettings};

fn voxen(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_voxen")).args(args).output().expect("run voxen")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn shipped_presets_are_what_settings_print_writes() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/presets");
    for q in Quality::ALL {
        let out = voxen(&["settings", "--print", "--quality", q.name()]);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        let printed = String::from_utf8(out.stdout).unwrap();
        let path = dir.join(format!("{}.toml", q.name()));
        let shipped = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(shipped, printed, "{} drifted from the code: regenerate it with `voxen settings --print --quality {}`", path.display(), q.name());
        assert_eq!(file::load(&path).unwrap(), RenderSettings::preset(q), "{}", path.display());
    }
    let defaults = voxen(&["settings", "--print"]);
    assert_eq!(file::parse(&String::from_utf8(defaults.stdout).unwrap(), Path::new("stdout")).unwrap(), RenderSettings::default());
}

#[test]
fn malformed_settings_files_exit_2_naming_file_and_key() {
    let dir = common::temp_dir("settings_bad");
    let cases = [
        ("unknown.toml", "[ssao]\nsampels = 8\n", "ssao.sampels"),
        ("range.toml", "[ssao]\nsamples = 0\n", "ssao.samples = 0: must be 1..=32"),
        ("type.toml", "[shadow]\nresolution = \"big\"\n", "shadow.resolution"),
        ("syntax.toml", "[ssao\nsamples = 8\n", "line 1"),
    ];
    for (name, text, needle) in cases {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        let ps = p.to_str().unwrap();
        let out_png = dir.join("x.png");
        for args in [
            vec!["settings", "--check", ps],
            vec!["render", "--settings", ps, "--size", "16x16", "--out", out_png.to_str().unwrap()],
            vec!["bench", "frame", "--settings", ps, "--scenes", "demo", "--sizes", "16x16", "--frames", "1"],
            vec!["view", "--settings", ps, "--exit-after", "1"],
        ] {
            let out = voxen(&args);
            let err = stderr(&out);
            assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
            assert!(err.contains(name) && err.contains(needle), "{args:?}: stderr lacks '{name}' / '{needle}': {err}");
            assert!(!err.contains("panicked"), "{err}");
        }
    }
    let missing = dir.join("missing.toml");
    let out = voxen(&["render", "--settings", missing.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("missing.toml"), "{}", stderr(&out));
}

#[test]
fn render_uses_the_settings_file() {
    if common::gpu().is_none() {
        return;
    }
    let dir = common::temp_dir("settings_render");
    let bright = dir.join("bright.toml");
    let mut s = RenderSettings::default();
    s.tonemap.exposure = 6.0;
    file::save(&s, &bright).unwrap();
    let render = |extra: &[&str], png: &str| {
        let out_png = dir.join(png);
        let mut args = vec!["render", "--size", "48x32", "--out", out_png.to_str().unwrap()];
        args.extend_from_slice(extra);
        let out = voxen(&args);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {}", stderr(&out));
        image::open(&out_png).unwrap().to_rgba8()
    };
    let base = render(&[], "base.png");
    let lit = render(&["--settings", bright.to_str().unwrap()], "bright.png");
    let mean = |i: &image::RgbaImage| i.pixels().map(|p| p[0] as u64 + p[1] as u64 + p[2] as u64).sum::<u64>() / i.pixels().len() as u64;
    assert!(mean(&lit) > mean(&base) + 10, "exposure 6 from the file did not brighten the render: {} vs {}", mean(&lit), mean(&base));
}

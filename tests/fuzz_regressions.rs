//! Replays the fuzzers' findings (`fuzz/regressions/<target>/`) and the hand-made seeds
//! (`fuzz/seeds/<target>/`) through the same entry points the fuzz targets call
//! (`voxen::scene::load::fuzz::Target::run`), with the panic catcher off: each must load or
//! fail with an error naming the input, never panic. No fuzzer needed.
use std::path::PathBuf;
use voxen::scene::load::fuzz::Target;

fn files(dir: &str, t: Target) -> Vec<PathBuf> {
    let d = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fuzz").join(dir).join(t.name());
    let mut v: Vec<PathBuf> = std::fs::read_dir(&d).map(|r| r.flatten().map(|e| e.path()).filter(|p| p.is_file()).collect()).unwrap_or_default();
    v.sort();
    v
}

#[test]
fn every_regression_and_seed_replays_without_panic() {
    let mut n = 0;
    for t in Target::ALL {
        for f in files("regressions", t).into_iter().chain(files("seeds", t)) {
            let data = std::fs::read(&f).expect("read");
            eprintln!("{}: {}", t.name(), f.display());
            t.run(&data);
            n += 1;
        }
    }
    assert!(n >= 15, "only {n} inputs");
}

/// The findings fixed so far stay errors (they were panics inside tobj / the gltf crate and a
/// point/colour mismatch in the PLY reader).
#[test]
fn fixed_findings_are_errors_naming_the_reason() {
    for (t, needle) in [(Target::Gltf, "GLB"), (Target::Obj, "index"), (Target::Ply, "'vertex' declared twice")] {
        let found = files("regressions", t);
        assert!(!found.is_empty(), "{}: regression inputs missing", t.name());
        for f in found {
            let data = std::fs::read(&f).expect("read");
            let path = t.input_path();
            let msg = match t {
                Target::Gltf => voxen::scene::load::gltf::load_bytes(&path, &data).err().map(|e| e.to_string()),
                Target::Obj => voxen::scene::load::obj::load_bytes(&path, &data).err().map(|e| e.to_string()),
                _ => voxen::voxel::io::ply::parse_ply(&path, &data).err().map(|e| e.to_string()),
            };
            let msg = msg.unwrap_or_else(|| panic!("{}: now loads", f.display()));
            assert!(msg.contains(needle) && msg.contains("input."), "{}: {msg}", f.display());
        }
    }
}

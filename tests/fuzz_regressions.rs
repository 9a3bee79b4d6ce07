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
/// point/colour mismatch in the PLY reader): every regression input is listed here with the
/// reason its error must name.
#[test]
fn fixed_findings_are_errors_naming_the_reason() {
    let expected: &[(Target, &str, &str)] = &[
        (Target::Gltf, "crash-82d7dc798e3b5ca8", "GLB"),
        // libFuzzer, sixth session: `gltf::Image::source` unwraps a missing uri / mimeType.
        (Target::Gltf, "image-without-source.gltf", "neither a uri nor a bufferView"),
        (Target::Gltf, "view-image-without-mime.gltf", "needs a mimeType"),
        (Target::Obj, "crash-abcaeab957b405f6", "index"),
        (Target::Ply, "crash-4061c96d7d5fe7d1", "'vertex' declared twice"),
    ];
    for t in [Target::Gltf, Target::Obj, Target::Ply] {
        let found = files("regressions", t);
        let names: Vec<String> = found.iter().map(|f| f.file_name().unwrap().to_string_lossy().into_owned()).collect();
        let listed: Vec<String> = expected.iter().filter(|e| e.0 == t).map(|e| e.1.to_string()).collect();
        assert_eq!(names, { let mut l = listed.clone(); l.sort(); l }, "{}: regression inputs and this list differ", t.name());
    }
    for &(t, file, needle) in expected {
        let f = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fuzz/regressions").join(t.name()).join(file);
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

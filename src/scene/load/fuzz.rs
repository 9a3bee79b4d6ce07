//! One entry point per loader for fuzzing (`fuzz/` targets, `examples/fuzz_mutate.rs`) and for
//! the regression corpus that `cargo test` replays (`tests/fuzz_regressions.rs`). Each runs the
//! loader on bytes and checks what must hold either way: a loaded result is internally
//! consistent, an error names the input file. A violated invariant panics, so a fuzzer reports
//! it like a crash. Referenced files resolve under a folder that does not exist, so nothing
//! outside the input is read.
#![deny(unsafe_code)]

use std::path::{Path, PathBuf};

use crate::voxel::storage::VoxelRead;

/// The loaders that take untrusted files.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// `.gltf` JSON or `.glb` (by content).
    Gltf,
    /// OBJ (its `mtllib` and maps resolve to missing files).
    Obj,
    /// MagicaVoxel `.vox`, flattened within the volume limits.
    Vox,
    /// Inviwo `.dat` header.
    Dat,
    /// NRRD with attached data (or a detached header).
    Nrrd,
    /// The gzip stream of an attached `encoding: gzip` NRRD (`uint16`, 8x8x8 after a fixed
    /// header): the decompressor and its exact-size (bomb) check.
    NrrdGzip,
    /// PLY point cloud (voxelized when small) or mesh (faces → a validated mesh).
    Ply,
    /// One slice of a slice stack (8/16-bit grey PNG or TIFF).
    Slice,
    /// Texture / LUT decoding (PNG, JPEG, TGA within the decoder limits).
    Image,
    /// A render-settings TOML file (`--settings FILE`, the viewer's Load, the presets).
    Settings,
    /// A transfer-function JSON file (`--tf FILE`).
    Tf,
}

impl Target {
    pub const ALL: [Target; 11] = [
        Target::Gltf,
        Target::Obj,
        Target::Vox,
        Target::Dat,
        Target::Nrrd,
        Target::NrrdGzip,
        Target::Ply,
        Target::Slice,
        Target::Image,
        Target::Settings,
        Target::Tf,
    ];

    /// The header [`Target::NrrdGzip`] puts before its input.
    pub const GZIP_HEADER: &'static [u8] = b"NRRD0004\ntype: uint16\ndimension: 3\nsizes: 8 8 8\nendian: big\nencoding: gzip\n\n";

    /// The target's name (fuzz target, corpus and regression folder).
    pub fn name(self) -> &'static str {
        match self {
            Target::Gltf => "gltf",
            Target::Obj => "obj",
            Target::Vox => "vox",
            Target::Dat => "dat",
            Target::Nrrd => "nrrd",
            Target::NrrdGzip => "nrrd_gzip",
            Target::Ply => "ply",
            Target::Slice => "slice",
            Target::Image => "image",
            Target::Settings => "settings",
            Target::Tf => "tf",
        }
    }

    pub fn from_name(name: &str) -> Option<Target> {
        Target::ALL.into_iter().find(|t| t.name() == name)
    }

    /// File extensions of seed files for this target.
    pub fn seed_extensions(self) -> &'static [&'static str] {
        match self {
            Target::Gltf => &["gltf", "glb"],
            Target::Obj => &["obj"],
            Target::Vox => &["vox"],
            Target::Dat => &["dat"],
            Target::Nrrd => &["nrrd", "nhdr"],
            Target::NrrdGzip => &["gz"],
            Target::Ply => &["ply"],
            Target::Slice => &["tif", "tiff", "png"],
            Target::Image => &["png", "jpg", "jpeg", "tga"],
            Target::Settings => &["toml"],
            Target::Tf => &["json"],
        }
    }

    /// The (nonexistent) path the input is loaded as.
    pub fn input_path(self) -> PathBuf {
        let ext = match self {
            Target::Image => "png",
            Target::NrrdGzip => "nrrd",
            t => t.seed_extensions()[0],
        };
        PathBuf::from(format!("/nonexistent-voxen-fuzz/input.{ext}"))
    }

    /// Runs the loader on `data`; panics when an invariant is broken.
    pub fn run(self, data: &[u8]) {
        let path = self.input_path();
        let named = |msg: String| assert!(msg.contains(path.to_str().unwrap_or("")), "error does not name the input: {msg}");
        match self {
            Target::Gltf => scene(&path, super::gltf::load_bytes(&path, data)),
            Target::Obj => scene(&path, super::obj::load_bytes(&path, data)),
            Target::Vox => match crate::voxel::io::vox::VoxScene::from_bytes(&path, data) {
                Ok(v) => {
                    let extent = v.extent();
                    if let Ok((map, _)) = v.flatten_checked(256, 1 << 22) {
                        let d = map.dims();
                        assert!((0..3).all(|k| d[k] <= extent[k]), "flattened {d:?} beyond the extent {extent:?}");
                    }
                }
                Err(e) => named(e.to_string()),
            },
            Target::Dat => match crate::voxel::io::raw::parse_dat(&path, data) {
                Ok(h) => assert!(matches!(h.source, crate::voxel::io::raw::SampleSource::File { .. })),
                Err(e) => named(e.to_string()),
            },
            Target::Nrrd => match crate::voxel::io::raw::parse_nrrd(&path, data) {
                Ok(h) => {
                    let n: u64 = h.spec.dims.iter().map(|&d| d as u64).product();
                    if n <= 1 << 20 {
                        match crate::voxel::io::raw::load_header_samples(&path, data, &h) {
                            Ok(g) => assert_eq!(g.data.len() as u64, n, "samples for {:?}", h.spec.dims),
                            Err(e) => named(e.to_string()),
                        }
                    }
                }
                Err(e) => named(e.to_string()),
            },
            Target::NrrdGzip => {
                let mut file = Self::GZIP_HEADER.to_vec();
                file.extend_from_slice(data);
                match crate::voxel::io::raw::parse_nrrd(&path, &file).and_then(|h| crate::voxel::io::raw::load_header_samples(&path, &file, &h)) {
                    Ok(g) => assert_eq!(g.data.len(), 512, "8x8x8 samples"),
                    Err(e) => named(e.to_string()),
                }
            }
            Target::Slice => match crate::voxel::io::slices::decode_slice(&path, data) {
                Ok(s) => {
                    assert_eq!(s.values.len() as u64, s.width as u64 * s.height as u64, "one value per pixel");
                    assert!(s.width <= super::MAX_TEXTURE_SIDE && s.height <= super::MAX_TEXTURE_SIDE);
                }
                Err(e) => named(e.to_string()),
            },
            Target::Ply => match crate::voxel::io::ply::parse_ply(&path, data) {
                Ok(pc) => {
                    if let Some(c) = &pc.colors {
                        assert_eq!(c.len(), pc.positions.len(), "one colour per point");
                    }
                    if let Some(n) = &pc.normals {
                        assert_eq!(n.len(), pc.positions.len(), "one normal per point");
                    }
                    assert!(pc.faces.iter().flatten().all(|&i| (i as usize) < pc.positions.len()), "face index out of range");
                    if pc.is_mesh() && pc.positions.len() <= 1 << 16 && pc.faces.len() <= 1 << 16 {
                        if let Err(e) = crate::scene::point_cloud::mesh_from_ply("fuzz", &pc) {
                            panic!("mesh from a parsed PLY is inconsistent: {e}");
                        }
                    }
                    if !pc.is_mesh() && pc.positions.len() <= 4096 {
                        if let Ok(v) = crate::scene::point_cloud::points_to_volume("fuzz", &pc, 16) {
                            let finite = pc.positions.iter().filter(|p| p.iter().all(|c| c.is_finite())).count();
                            assert!(v.occupied_count(0.5) <= finite && v.occupied_count(0.5) >= 1, "{} voxels from {finite} points", v.occupied_count(0.5));
                        }
                    }
                    if pc.positions.len() <= 4096 {
                        if let Some((map, _)) = crate::voxel::io::ply::points_to_voxels(&pc, 1.0) {
                            let finite = pc.positions.iter().filter(|p| p.iter().all(|c| c.is_finite())).count();
                            assert!(map.count() <= finite, "{} voxels from {finite} points", map.count());
                        }
                    }
                }
                Err(e) => named(e.to_string()),
            },
            Target::Image => {
                for p in [path.clone(), path.with_extension("tga")] {
                    match super::decode_image_bytes(&p, data, None) {
                        Ok(img) => {
                            assert!(img.width() > 0 && img.height() > 0);
                            assert!(img.width() <= super::MAX_TEXTURE_SIDE && img.height() <= super::MAX_TEXTURE_SIDE);
                        }
                        Err(e) => assert_eq!(e.path(), p, "{e}"),
                    }
                }
            }
            Target::Settings => settings(&path, data),
            Target::Tf => transfer_function(data),
        }
    }
}

/// A settings file that parses is valid and survives a print/parse round trip unchanged; one
/// that does not names the file.
fn settings(path: &Path, data: &[u8]) {
    use crate::settings::file;
    let Ok(text) = std::str::from_utf8(data) else { return };
    match file::parse(text, path) {
        Ok(s) => {
            let printed = file::to_toml(&s, None);
            match file::parse(&printed, path) {
                Ok(again) => assert_eq!(file::to_toml(&again, None), printed, "settings do not round-trip"),
                Err(e) => panic!("printed settings do not parse back: {e}\n{printed}"),
            }
        }
        Err(e) => assert!(e.to_string().starts_with(path.to_str().unwrap_or("")), "error does not name the file: {e}"),
    }
}

/// A transfer function that parses gives a finite table in range and survives a JSON round trip.
fn transfer_function(data: &[u8]) {
    use crate::scene::transfer::{file, table::TfTable};
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(tf) = file::parse_transfer_function(text) else { return };
    let table = TfTable::from_tf(&tf);
    for u in [0.0f32, 0.25, 0.5, 0.75, 1.0] {
        let v = table.sample(u);
        assert!(v.iter().all(|c| c.is_finite()), "non-finite table entry {v:?} at {u}");
        assert!((0.0..=1.0).contains(&v[3]), "opacity {} outside 0..1 at {u}", v[3]);
    }
    let json = file::to_json(&tf);
    if let Err(e) = file::parse_transfer_function(&json) {
        panic!("a printed transfer function does not parse back: {e}\n{json}");
    }
}

fn scene(path: &Path, r: Result<(super::Scene, Vec<super::PendingTexture>), super::LoadError>) {
    match r {
        Ok((s, pending)) => {
            for m in &s.meshes {
                if let Err(e) = m.validate() {
                    panic!("loaded mesh '{}' is inconsistent: {e}", m.name);
                }
                assert!(m.material < s.materials.len(), "mesh '{}' material {} of {}", m.name, m.material, s.materials.len());
            }
            assert_eq!(s.textures.len(), pending.len().max(s.textures.len()));
            for p in &pending {
                assert!(p.index < s.textures.len(), "pending texture {} of {}", p.index, s.textures.len());
            }
            for n in &s.nodes {
                assert!(n.children.iter().all(|&c| c < s.nodes.len()) && n.meshes.iter().all(|&m| m < s.meshes.len()));
            }
            let _ = s.instances();
        }
        Err(e) => assert_eq!(e.path(), path, "{e}"),
    }
}

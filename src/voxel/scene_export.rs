//! "Export voxels" of the Voxelizer tool: the scene's meshes voxelized on the CPU
//! (`voxelize::voxelize`, surface) on a given grid (the one the GPU voxelizer uses,
//! `render::gpu_voxels::planned_mapping`), written by extension as MagicaVoxel `.vox`
//! (`io::vox::save_vox`, split into models of at most 256 voxels per side) or as the greedy cube
//! mesh in world units (`.gltf`, `.glb`, `.obj`: `mesh::export::write_mesh`). Every error
//! names the file.
#![deny(unsafe_code)]
use super::input::{from_scene, VoxelizeInput};
use super::io::vox;
use super::mesh::{export, mesh_volume, Method};
use super::storage::VoxelRead;
use super::voxelize::{voxelize, GridMapping, Resolution, VoxelizeOptions, Voxelized};
use crate::scene::Scene;
use std::path::Path;

/// The extensions `export_scene_voxels` writes.
pub const FORMATS: [&str; 4] = ["vox", "gltf", "glb", "obj"];

/// What an export wrote.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ExportSummary {
    pub voxels: usize,
    pub dims: [u32; 3],
}

/// The scene's meshes voxelized (surface) on `grid`.
pub fn voxelize_scene(scene: &Scene, grid: &GridMapping) -> Result<Voxelized, String> {
    let inputs: Vec<VoxelizeInput> = from_scene(scene);
    if inputs.is_empty() {
        return Err("the scene has no meshes to voxelize".into());
    }
    let opts = VoxelizeOptions { resolution: Resolution::Dims(grid.dims), bounds: Some(grid.world_box()), solid: false, allow_open: true };
    voxelize(&inputs, &opts).map_err(|e| e.to_string())
}

/// Voxelizes `scene` on `grid` and writes the voxels to `path` (format by extension).
pub fn export_scene_voxels(scene: &Scene, grid: &GridMapping, path: &Path) -> Result<ExportSummary, String> {
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    if !FORMATS.contains(&ext.as_str()) {
        return Err(format!("{}: unknown voxel export format '.{ext}' (use .vox, .gltf, .glb or .obj)", path.display()));
    }
    let v = voxelize_scene(scene, grid).map_err(|e| format!("{}: {e}", path.display()))?;
    let voxels = v.voxels.count();
    if voxels == 0 {
        return Err(format!("{}: no voxels to export (the meshes are outside the voxelizer volume)", path.display()));
    }
    if ext == "vox" {
        vox::save_vox(path, &v.voxels).map_err(|e| e.to_string())?;
    } else {
        let mut mesh = mesh_volume(&v.voxels, Method::Greedy);
        // Grid units to world units.
        for p in &mut mesh.vertices {
            p.position = [0, 1, 2].map(|k| grid.origin[k] + p.position[k] * grid.voxel_size[k]);
        }
        export::write_mesh(path, &mesh).map_err(|e| e.to_string())?;
    }
    Ok(ExportSummary { voxels, dims: v.mapping.dims })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{primitives, Material, Model, Node};
    use glam::DAffine3;

    fn plane_scene() -> Scene {
        let mut s = Scene::new("plane");
        s.meshes.push(primitives::plane(4.0, 2.0, 1, 1, 1.0));
        s.materials.push(Material::default());
        s.nodes.push(Node::new("p", DAffine3::IDENTITY).with_meshes(vec![0]));
        s.models.push(Model::new("m", vec![0]));
        s
    }

    fn occupied(v: &dyn VoxelRead) -> Vec<[i64; 3]> {
        let mut out = Vec::new();
        v.for_each_occupied(&mut |p, _| out.push(p.map(i64::from)));
        let lo = [0, 1, 2].map(|k| out.iter().map(|p| p[k]).min().unwrap_or(0));
        let mut out: Vec<[i64; 3]> = out.into_iter().map(|p| [0, 1, 2].map(|k| p[k] - lo[k])).collect();
        out.sort();
        out
    }

    /// A 4 x 2 plane on a 300-voxel grid (wider than one MagicaVoxel model): the .vox holds
    /// every voxel, in the same places (up to the file's translation), read back through the
    /// project's own loader.
    #[test]
    fn exported_vox_round_trips_through_the_loader() {
        let s = plane_scene();
        let grid = GridMapping::fit(VoxelizeInput::bounds(&from_scene(&s)).unwrap(), Resolution::Cube(300)).unwrap();
        assert_eq!(grid.dims[0], 300);
        let dir = std::env::temp_dir().join(format!("voxen_test_{}_scene_export", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("plane.vox");
        let sum = export_scene_voxels(&s, &grid, &path).expect("export");
        let original = voxelize_scene(&s, &grid).unwrap();
        assert_eq!(sum.voxels, original.voxels.count());
        assert!(sum.voxels >= 300 * 150, "{} voxels", sum.voxels);
        let (back, _) = vox::load_vox_volume(&path, 4096, 1 << 26).expect("load");
        assert_eq!(back.count(), sum.voxels);
        assert_eq!(occupied(&back), occupied(&original.voxels), "voxels moved in the round trip");
        assert!(vox::load_vox(&path).unwrap().models.len() >= 2, "a 300-wide grid needs two models");
        // The cube mesh, in world units: its bounds are the plane's (to a voxel).
        let gl = dir.join("plane.gltf");
        export_scene_voxels(&s, &grid, &gl).expect("gltf");
        let (doc, _, _) = gltf::import(&gl).expect("the glTF loads");
        let b = doc.meshes().next().unwrap().primitives().next().unwrap().bounding_box();
        let vs = f64::from(grid.voxel_size[0]);
        assert!((f64::from(b.min[0]) + 2.0).abs() <= vs + 1e-4 && (f64::from(b.max[0]) - 2.0).abs() <= vs + 1e-4, "{b:?}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn errors_name_the_file() {
        let s = plane_scene();
        let grid = GridMapping::cube([-2.0; 3], 4.0, 8);
        let e = export_scene_voxels(&s, &grid, Path::new("out.png")).unwrap_err();
        assert!(e.contains("out.png") && e.contains("unknown voxel export format"), "{e}");
        let missing = Path::new("/nonexistent-dir/voxels.vox");
        let e = export_scene_voxels(&s, &grid, missing).unwrap_err();
        assert!(e.contains("/nonexistent-dir/voxels.vox"), "{e}");
        let e = export_scene_voxels(&Scene::new("empty"), &grid, Path::new("x.vox")).unwrap_err();
        assert!(e.contains("x.vox") && e.contains("no meshes"), "{e}");
        let far = GridMapping::cube([100.0; 3], 1.0, 8);
        let e = export_scene_voxels(&s, &far, Path::new("y.vox")).unwrap_err();
        assert!(e.contains("y.vox"), "{e}");
    }
}

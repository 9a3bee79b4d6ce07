//! Command-line front ends for `voxen voxelize` and `voxen mesh` (wired into the binary's
//! subcommands by the integrator). Long work shows an indicatif progress bar; each command
//! ends with one summary line (voxels, bricks, bytes, seconds).

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context;

use crate::app::exit::{bad_input, OutputFailed};
use indicatif::{ProgressBar, ProgressStyle};

use super::bricks::BrickMap;
use super::grid::DensityGrid;
use super::input::load_model;
use super::io::{raw, vox};
use super::mesh::{export, mesh_volume, Method};
use super::storage::VoxelRead;
use super::voxelize::{voxelize_with_progress, Resolution, VoxelizeOptions};

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshMethod {
    Cubes,
    Greedy,
    SurfaceNets,
}

impl From<MeshMethod> for Method {
    fn from(m: MeshMethod) -> Self {
        match m {
            MeshMethod::Cubes => Method::Cubes,
            MeshMethod::Greedy => Method::Greedy,
            MeshMethod::SurfaceNets => Method::SurfaceNets,
        }
    }
}

/// `voxen voxelize MODEL --res N [--solid] [--out F.vox|F.raw|F.gltf|F.glb|F.obj]`
#[derive(clap::Args, Debug, Clone)]
pub struct VoxelizeArgs {
    /// Mesh to voxelize (.obj, .gltf, .glb, .ply with faces), or a PLY point cloud (occupancy
    /// + average colour per voxel; --res N only, --solid does not apply).
    pub model: PathBuf,
    /// Resolution: N (longest side, cubic voxels) or NXxNYxNZ.
    #[arg(long, default_value = "128")]
    pub res: String,
    /// Fill the interior (watertight meshes only, unless --allow-open).
    #[arg(long)]
    pub solid: bool,
    /// With --solid: fill only rows that cross the surface an even number of times.
    #[arg(long)]
    pub allow_open: bool,
    /// Output: .vox, .raw (u8 occupancy + .nhdr header), .gltf/.glb/.obj (cube mesh).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Mesher for mesh outputs.
    #[arg(long, value_enum, default_value = "greedy")]
    pub method: MeshMethod,
}

/// `voxen mesh IN.vox --method cubes|greedy|surface-nets --out F.gltf|F.obj`
#[derive(clap::Args, Debug, Clone)]
pub struct MeshArgs {
    /// Input voxels: .vox, or a scalar volume (.dat, .nrrd, .nhdr, a folder of PNG/TIFF slices)
    /// thresholded at --iso.
    pub input: PathBuf,
    #[arg(long, value_enum, default_value = "greedy")]
    pub method: MeshMethod,
    /// Output mesh (.gltf, .glb, .obj).
    #[arg(long)]
    pub out: PathBuf,
    /// Threshold for scalar volumes.
    #[arg(long, default_value_t = 128.0)]
    pub iso: f32,
}

pub fn parse_resolution(s: &str) -> anyhow::Result<Resolution> {
    let parts: Vec<&str> = s.split(['x', 'X', '×']).collect();
    let Ok(nums) = parts.iter().map(|p| p.trim().parse::<u32>()).collect::<Result<Vec<u32>, _>>() else {
        return bad_input(format!("bad --res '{s}': expected N or NXxNYxNZ with positive integers"));
    };
    match nums.as_slice() {
        [n] if *n > 0 => Ok(Resolution::Cube(*n)),
        [x, y, z] if *x > 0 && *y > 0 && *z > 0 => Ok(Resolution::Dims([*x, *y, *z])),
        _ => bad_input(format!("bad --res '{s}': expected N or NXxNYxNZ with positive values")),
    }
}

fn ext(p: &Path) -> String {
    p.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase()
}

fn bar(len: u64, msg: &str) -> ProgressBar {
    let pb = ProgressBar::new(len);
    if let Ok(style) = ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ({elapsed})") {
        pb.set_style(style.progress_chars("=> "));
    }
    pb.set_message(msg.to_string());
    pb
}

pub fn summary(map: &BrickMap, seconds: f64) -> String {
    format!(
        "voxels {}, bricks {}, bytes {} ({:.1} B/voxel), seconds {:.3}",
        map.count(),
        map.brick_count(),
        map.memory_bytes(),
        map.bytes_per_voxel(),
        seconds
    )
}

/// `voxen voxelize CLOUD.ply`: the points' occupancy and average colour at `res`.
fn run_voxelize_points(args: &VoxelizeArgs, res: Resolution, pc: &super::io::ply::PointCloud, t: Instant) -> anyhow::Result<()> {
    let Resolution::Cube(n) = res else {
        return bad_input(format!("{}: a point cloud takes --res N (voxels along the longest side), not per-axis sizes", args.model.display()));
    };
    if args.solid {
        return bad_input(format!("{}: --solid needs a closed mesh; a point cloud has no inside", args.model.display()));
    }
    let name = args.model.file_stem().and_then(|s| s.to_str()).unwrap_or("points");
    let vol = crate::scene::point_cloud::points_to_volume(name, pc, n).map_err(|e| crate::app::exit::BadInput(format!("{}: {e}", args.model.display())))?;
    let map = BrickMap::from_read(&vol.to_dense(0.5));
    if let Some(out) = &args.out {
        check_output(out, &["vox", "raw", "gltf", "glb", "obj"])?;
        write_voxels(out, &map, args.method.into()).map_err(|e| OutputFailed(format!("writing {}: {e:#}", out.display())))?;
    }
    println!("{} (points {}, dims {:?}, voxel size {:?})", summary(&map, t.elapsed().as_secs_f64()), pc.positions.len(), vol.dims, vol.voxel_size.x);
    Ok(())
}

pub fn run_voxelize(args: &VoxelizeArgs) -> anyhow::Result<()> {
    let t = Instant::now();
    let res = parse_resolution(&args.res)?;
    if ext(&args.model) == "ply" {
        let pc = super::io::ply::load_ply(&args.model)?;
        if !pc.is_mesh() {
            return run_voxelize_points(args, res, &pc, t);
        }
    }
    let inputs = load_model(&args.model).with_context(|| format!("loading {}", args.model.display()))?;
    let opts = VoxelizeOptions { resolution: res, bounds: None, solid: args.solid, allow_open: args.allow_open };
    let pb = bar(0, "voxelizing");
    let v = voxelize_with_progress(&inputs, &opts, &|d, n| {
        pb.set_length(n as u64);
        pb.set_position(d as u64);
    })
    .with_context(|| format!("voxelizing {}", args.model.display()))?;
    pb.finish_and_clear();
    if let Some(out) = &args.out {
        check_output(out, &["vox", "raw", "gltf", "glb", "obj"])?;
        write_voxels(out, &v.voxels, args.method.into()).map_err(|e| OutputFailed(format!("writing {}: {e:#}", out.display())))?;
    }
    println!("{} (dims {:?}, voxel size {:?})", summary(&v.voxels, t.elapsed().as_secs_f64()), v.mapping.dims, v.mapping.voxel_size);
    Ok(())
}

fn write_voxels(out: &Path, map: &BrickMap, method: Method) -> anyhow::Result<()> {
    match ext(out).as_str() {
        "vox" => vox::save_vox(out, map)?,
        "raw" => {
            let d = map.dims();
            let mut g = DensityGrid::new(d, 0.0);
            map.for_each_occupied(&mut |p, _| g.set(p, 255.0));
            raw::save_raw_u8(out, &g)?;
            let name = out.file_name().and_then(|n| n.to_str()).unwrap_or("volume.raw");
            let hdr = format!(
                "NRRD0004\ntype: uchar\ndimension: 3\nsizes: {} {} {}\nencoding: raw\ndata file: {}\n",
                d[0], d[1], d[2], name
            );
            let hp = out.with_extension("nhdr");
            std::fs::write(&hp, hdr).with_context(|| format!("writing {}", hp.display()))?;
        }
        "gltf" | "glb" | "obj" => {
            let mesh = mesh_volume(map, method);
            export::write_mesh(out, &mesh)?;
        }
        other => return bad_input(format!("{}: unknown output format '.{other}' (use .vox, .raw, .gltf, .glb or .obj)", out.display())),
    }
    Ok(())
}

/// Refuses an output path whose extension is not one of `exts` (before any work is done).
fn check_output(out: &Path, exts: &[&str]) -> anyhow::Result<()> {
    let e = ext(out);
    if exts.contains(&e.as_str()) {
        Ok(())
    } else {
        bad_input(format!("{}: unknown output format '.{e}' (use {})", out.display(), exts.iter().map(|x| format!(".{x}")).collect::<Vec<_>>().join(", ")))
    }
}

/// `voxen mesh` loads volumes through the same guarded loaders (and size limits) as `render`.
pub fn run_mesh(args: &MeshArgs) -> anyhow::Result<()> {
    use crate::scene::volume::{MAX_VOLUME_SIDE, MAX_VOLUME_VOXELS};
    let t = Instant::now();
    check_output(&args.out, &["gltf", "glb", "obj"])?;
    let map = match ext(&args.input).as_str() {
        _ if args.input.is_dir() => {
            BrickMap::from_read(&super::io::slices::load_slice_stack(&args.input, MAX_VOLUME_SIDE, MAX_VOLUME_VOXELS)?.threshold(args.iso))
        }
        "vox" => vox::load_vox_volume(&args.input, MAX_VOLUME_SIDE, MAX_VOLUME_VOXELS)?.0,
        "dat" | "nrrd" | "nhdr" => BrickMap::from_read(&raw::load_volume_checked(&args.input, MAX_VOLUME_SIDE, MAX_VOLUME_VOXELS)?.threshold(args.iso)),
        other => return bad_input(format!("{}: unknown input format '.{other}' (use .vox, .dat, .nrrd or .nhdr)", args.input.display())),
    };
    let pb = ProgressBar::new_spinner();
    pb.set_message("meshing");
    let mesh = mesh_volume(&map, args.method.into());
    pb.finish_and_clear();
    export::write_mesh(&args.out, &mesh).map_err(|e| OutputFailed(format!("writing {}: {e:#}", args.out.display())))?;
    println!("{}, triangles {}, vertices {}", summary(&map, t.elapsed().as_secs_f64()), mesh.triangle_count(), mesh.vertices.len());
    Ok(())
}

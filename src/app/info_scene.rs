//! `voxen info SCENE [render flags]`: what a scene made voxen build, measured after rendering
//! its frame(s) as `voxen render` would: the optional pass groups created, every pipeline
//! created (by name), the passes the frame graph ran and culled, the draws, the GPU bytes
//! (graph transients after aliasing, graph-owned persistent and history resources, and every
//! live gpu-allocator allocation grouped by name) and the CPU bytes of the scene's data.
//! `--json FILE` writes the same report for scripts and tests.
#![deny(unsafe_code)]
use super::graph_cmd::{inspect, prepare};
use super::render_cmd::RenderArgs;
use anyhow::Context;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::PathBuf;

#[derive(clap::Args, Debug, Clone)]
pub struct InfoArgs {
    #[command(flatten)]
    pub render: RenderArgs,
    /// With a scene: also write the report as JSON.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

#[derive(Serialize, Debug)]
pub struct SceneReport {
    pub scene: String,
    pub size: [u32; 2],
    pub meshes: usize,
    pub triangles: u64,
    pub textures: usize,
    pub volumes: usize,
    pub voxels: u64,
    pub point_clouds: usize,
    pub points: u64,
    /// Optional pass groups created: "voxel", "points".
    pub pass_groups: Vec<&'static str>,
    /// Names of every pipeline created, in creation order.
    pub pipelines: Vec<String>,
    /// Passes the last frame graph ran, in order, and those it culled.
    pub passes_run: Vec<String>,
    pub passes_culled: Vec<String>,
    pub draws: usize,
    pub instances: usize,
    pub gpu_transient_bytes: u64,
    pub gpu_graph_persistent_bytes: u64,
    pub gpu_allocated_bytes: u64,
    pub gpu_reserved_bytes: u64,
    /// Live allocations grouped by the first dot-separated part of their name.
    pub gpu_bytes_by_name: BTreeMap<String, u64>,
    /// Every live allocation's name (for finer checks than the groups).
    pub gpu_allocations: Vec<String>,
    pub cpu_bytes: CpuBytes,
}

#[derive(Serialize, Debug)]
pub struct CpuBytes {
    pub meshes: u64,
    pub textures: u64,
    pub volumes: u64,
    pub points: u64,
    pub total: u64,
}

pub fn run(args: &InfoArgs) -> anyhow::Result<()> {
    let r = &args.render;
    if r.scene.is_none() {
        return super::info::run(r.validate);
    }
    let report = build(r)?;
    print(&report);
    if let Some(path) = &args.json {
        let text = serde_json::to_string_pretty(&report)?;
        std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(())
}

/// Renders `r.frames` frames of the scene and reports what they built.
pub fn build(r: &RenderArgs) -> anyhow::Result<SceneReport> {
    let mut p = prepare(r)?;
    // `prepare` rendered frames 1..N-1: the graph of frame N, then frame N itself (whose
    // allocations and draws are reported).
    let graph = inspect(&mut p, r)?;
    p.headless.render(&p.scene, &p.settings, 1)?;
    p.headless.finish()?;
    let stats = p.headless.renderer.stats().clone();
    let memory = p.gpu.memory_report()?;
    let mut by_name = BTreeMap::new();
    for (name, bytes) in &memory.allocations {
        let group = name.split(['.', ' ', '[']).next().unwrap_or(name).to_string();
        *by_name.entry(group).or_insert(0) += bytes;
    }
    let groups = p.headless.renderer.pass_groups();
    let scene = &p.scene;
    let cpu = scene.cpu_bytes();
    Ok(SceneReport {
        scene: scene.name.clone(),
        size: graph.output,
        meshes: scene.meshes.len(),
        triangles: scene.meshes.iter().map(|m| m.indices.len() as u64 / 3).sum(),
        textures: scene.textures.len(),
        volumes: scene.volumes.len(),
        voxels: scene.volumes.iter().map(|v| v.dims.iter().map(|&d| d as u64).product::<u64>()).sum(),
        point_clouds: scene.point_clouds.len(),
        points: scene.point_clouds.iter().map(|c| c.len() as u64).sum(),
        pass_groups: [("voxel", groups.voxel), ("points", groups.points)].into_iter().filter(|g| g.1).map(|g| g.0).collect(),
        pipelines: p.gpu.pipelines_created(),
        passes_run: graph.passes.iter().filter(|x| x.live).map(|x| x.id.to_string()).collect(),
        passes_culled: graph.culled.iter().map(|id| id.to_string()).collect(),
        draws: stats.draws,
        instances: stats.total_instances,
        gpu_transient_bytes: graph.transient_bytes,
        gpu_graph_persistent_bytes: graph.resources.iter().filter(|x| matches!(x.kind, "persistent" | "history")).map(|x| x.bytes).sum(),
        gpu_allocated_bytes: memory.allocated_bytes,
        gpu_reserved_bytes: memory.reserved_bytes,
        gpu_bytes_by_name: by_name,
        gpu_allocations: memory.allocations.iter().map(|(n, _)| n.clone()).collect(),
        cpu_bytes: CpuBytes { meshes: cpu.meshes, textures: cpu.textures, volumes: cpu.volumes, points: cpu.points, total: cpu.total() },
    })
}

fn mib(b: u64) -> String {
    format!("{:.2} MiB", b as f64 / (1024.0 * 1024.0))
}

fn print(r: &SceneReport) {
    println!("scene       {}: {} meshes ({} triangles), {} textures, {} volumes ({} voxels), {} point clouds ({} points)", r.scene, r.meshes, r.triangles, r.textures, r.volumes, r.voxels, r.point_clouds, r.points);
    let c = &r.cpu_bytes;
    println!("cpu memory  {} (meshes {}, textures {}, volumes {}, points {})", mib(c.total), mib(c.meshes), mib(c.textures), mib(c.volumes), mib(c.points));
    let groups = if r.pass_groups.is_empty() { "none (no voxel or point-cloud pipelines)".to_string() } else { r.pass_groups.join(", ") };
    println!("pass groups {groups}");
    println!("pipelines   {} created: {}", r.pipelines.len(), r.pipelines.join(" "));
    println!("frame       {}x{}: {} passes run, {} culled, {} draws ({} instances)", r.size[0], r.size[1], r.passes_run.len(), r.passes_culled.len(), r.draws, r.instances);
    println!("  run       {}", r.passes_run.join(" "));
    if !r.passes_culled.is_empty() {
        println!("  culled    {}", r.passes_culled.join(" "));
    }
    println!("gpu memory  {} allocated ({} in device blocks)", mib(r.gpu_allocated_bytes), mib(r.gpu_reserved_bytes));
    println!("  graph     {} transient (after aliasing), {} persistent/history", mib(r.gpu_transient_bytes), mib(r.gpu_graph_persistent_bytes));
    let mut groups: Vec<_> = r.gpu_bytes_by_name.iter().collect();
    groups.sort_by(|a, b| b.1.cmp(a.1));
    let list: Vec<String> = groups.iter().map(|(n, b)| format!("{n} {}", mib(**b))).collect();
    println!("  by name   {}", list.join(", "));
}

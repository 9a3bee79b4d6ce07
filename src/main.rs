//! voxen command line: view | render | graph | voxelize | mesh | info | bench.
#![deny(unsafe_code)]
use clap::{Parser, Subcommand};
use std::process::ExitCode;
use voxen::app::{bench, graph_cmd, info_scene, render_cmd, settings_cmd, viewer};
use voxen::voxel::cli::{run_mesh, run_voxelize, MeshArgs, VoxelizeArgs};

#[derive(Parser)]
#[command(name = "voxen", version, about = "Renders polygon scenes and voxel data together on Vulkan.",
    long_about = "Renders polygon scenes and voxel data together on a hand-written Vulkan backend.\n\n\
    With no command: opens the built-in demo in a window when a display is present (DISPLAY or \
    WAYLAND_DISPLAY), otherwise renders it headless to voxen-demo.png.\n\n\
    Exit codes: 0 ok; 1 internal failure (no usable Vulkan device, a Vulkan or validation \
    error, an output that cannot be written); 2 bad input (a missing or malformed scene, volume \
    or texture file, a bad argument value).")]
struct Cli {
    #[command(subcommand)]
    command: Option<Cmd>,
    /// Let files name other files (glTF URIs, MTL textures, .dat ObjectFileName, NRRD data
    /// file) by absolute paths or paths outside their own folder (refused by default).
    #[arg(long, global = true)]
    allow_outside_paths: bool,
}

#[derive(Subcommand)]
enum Cmd {
    /// Open a scene in the interactive viewer (egui panel, F12 screenshot, Esc mouse capture).
    View(viewer::ViewArgs),
    /// Render a scene headless to a PNG.
    Render(render_cmd::RenderArgs),
    /// Write the compiled render graph of one frame as Graphviz DOT (--dot) and/or JSON (--json).
    Graph(graph_cmd::GraphArgs),
    /// Print the Vulkan device, its features, limits and memory heaps; with a scene (and any
    /// `render` flags), what rendering it built: passes run, pipelines created, GPU and CPU bytes.
    Info(info_scene::InfoArgs),
    /// Voxelize a mesh (OBJ/glTF) on the CPU: exact surface or solid voxels, to .vox/.raw/.gltf/.obj.
    Voxelize(VoxelizeArgs),
    /// Mesh a voxel file (.vox, raw volume) with cubes, greedy quads or surface nets.
    Mesh(MeshArgs),
    /// Benchmarks (CPU and GPU time per pass).
    Bench(bench::BenchArgs),
    /// Print the render settings (defaults or a preset) as TOML, or check a settings file.
    Settings(settings_cmd::SettingsArgs),
}

fn main() -> ExitCode {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let cli = Cli::parse();
    voxen::scene::load::set_allow_outside_paths(cli.allow_outside_paths);
    let result = match cli.command {
        Some(Cmd::View(a)) => viewer::run(&a),
        Some(Cmd::Render(a)) => render_cmd::run(&a),
        Some(Cmd::Graph(a)) => graph_cmd::run(&a),
        Some(Cmd::Info(a)) => info_scene::run(&a),
        Some(Cmd::Bench(a)) => bench::run(&a),
        Some(Cmd::Voxelize(a)) => run_voxelize(&a),
        Some(Cmd::Mesh(a)) => run_mesh(&a),
        Some(Cmd::Settings(a)) => settings_cmd::run(&a),
        None if viewer::has_display() => viewer::run(&viewer::ViewArgs {
            scene: None,
            size: (1280, 720),
            validate: false,
            capture_frame: None,
            no_vsync: false,
            exit_after: None,
            resize_test: false,
            soak_test: None,
            edit_test: false,
            ui_test: false,
            screenshot_after: None,
            select_node: None,
            shader_dir: None,
            ui_layout: None,
            post: Default::default(),
            points: Default::default(),
            volume: Default::default(),
            terrain: Default::default(),
        }),
        None => {
            println!("no display found (DISPLAY/WAYLAND_DISPLAY unset): rendering the demo headless");
            let mut args = render_cmd::RenderArgs {
                scene: None,
                out: "voxen-demo.png".into(),
                size: (1280, 720),
                camera: None,
                look_at: None,
                fov: None,
                view: voxen::settings::View::Final,
                frames: 1,
                validate: false,
                capture_frame: None,
                phong: false,
                post: Default::default(),
                points: Default::default(),
                pbr: false,
                cascades: false,
                parallax: false,
                voxel_mode: (voxen::settings::VoxelRenderMode::RayMarch, voxen::settings::ScalarMode::Iso),
                gpu_voxelize: None,
                voxels_only: false,
                terrain_budget: None,
                volume: Default::default(),
                terrain: Default::default(),
                reference: Default::default(),
            };
            args.out = std::env::current_dir().map(|d| d.join("voxen-demo.png")).unwrap_or(args.out);
            render_cmd::run(&args)
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(voxen::app::exit::exit_code(&e))
        }
    }
}

//! The developer side panel: metrics, per-pass GPU times and toggles, view (xray) selection,
//! cameras, scene loading and shaders. (The full tool set of the original is a later issue.)
#![deny(unsafe_code)]
use crate::graph::PassId;
use crate::scene::Scene;
use crate::settings::{DebugChannel, RenderSettings, Shading, ToneOperator, View};
use crate::shaders::ShaderSource;
use std::path::PathBuf;

/// What the user asked for this frame.
#[derive(Clone, Debug, PartialEq)]
pub enum UiAction {
    LoadScene(PathBuf),
    RecompileShaders,
    Screenshot,
    Shutdown,
    /// Re-voxelize the scene's meshes (GPU voxel source, on-demand mode).
    Revoxelize,
    /// Keep (or stop keeping) a report of each executed frame graph for the render-graph view.
    CaptureGraph(bool),
}

pub struct PanelModel<'a> {
    pub fps: f32,
    pub frame_ms: f32,
    pub device: &'a str,
    pub gpu_timings: &'a [(PassId, f64)],
    pub cpu_timings: &'a [(PassId, f64)],
    pub culled: &'a [PassId],
    pub draws: usize,
    pub instances: usize,
    pub settings: &'a mut RenderSettings,
    pub scene: &'a mut Scene,
    pub scene_path: &'a mut String,
    pub status: &'a [String],
    pub shaders: Vec<(String, ShaderSource)>,
    pub shader_errors: Vec<(String, String)>,
    pub validation_errors: usize,
    pub actions: &'a mut Vec<UiAction>,
    /// The last executed frame graph (while `graph_capture` is on).
    pub graph: Option<&'a crate::graph::GraphReport>,
    pub graph_capture: bool,
}

pub fn show(ui: &mut egui::Ui, m: PanelModel) {
    egui::Panel::left("voxen.tools").resizable(true).default_size(300.0).show(ui, |ui| {
        egui::ScrollArea::vertical().show(ui, |ui| {
            ui.heading("voxen");
            ui.label(format!("{:.0} fps   {:.2} ms", m.fps, m.frame_ms));
            ui.label(format!("{}   draws {} / {}", m.device, m.draws, m.instances));
            if m.validation_errors > 0 {
                ui.colored_label(egui::Color32::RED, format!("{} validation errors (see log)", m.validation_errors));
            }
            ui.horizontal(|ui| {
                if ui.button("Screenshot (F12)").clicked() {
                    m.actions.push(UiAction::Screenshot);
                }
                if ui.button("Shutdown").clicked() {
                    m.actions.push(UiAction::Shutdown);
                }
            });
            profiler(ui, &m);
            passes(ui, m.settings);
            post(ui, m.settings);
            voxels(ui, m.settings);
            gpu_voxels(ui, m.settings, m.actions);
            view(ui, m.settings);
            cameras(ui, m.scene);
            scene(ui, m.scene_path, m.status, m.actions);
            shaders(ui, &m.shaders, &m.shader_errors, m.actions);
            super::graph_view::show(ui, m.graph, m.graph_capture, m.actions);
            ui.small("Esc: mouse to camera/UI · right Ctrl: hide panel · WASD/QE, Shift fast · F12 screenshot · Ctrl+Q quit");
        });
    });
}

fn profiler(ui: &mut egui::Ui, m: &PanelModel) {
    egui::CollapsingHeader::new("Profiler").default_open(true).show(ui, |ui| {
        egui::Grid::new("timings").striped(true).show(ui, |ui| {
            ui.label("pass");
            ui.label("GPU ms");
            ui.label("CPU ms");
            ui.end_row();
            for (pass, gpu) in m.gpu_timings {
                ui.label(pass.to_string());
                ui.label(format!("{gpu:.3}"));
                let cpu = m.cpu_timings.iter().find(|(n, _)| n == pass).map(|(_, c)| format!("{c:.3}")).unwrap_or_default();
                ui.label(cpu);
                ui.end_row();
            }
        });
        if !m.culled.is_empty() {
            let names: Vec<String> = m.culled.iter().map(PassId::to_string).collect();
            ui.small(format!("culled: {}", names.join(", ")));
        }
    });
}

fn passes(ui: &mut egui::Ui, s: &mut RenderSettings) {
    egui::CollapsingHeader::new("Passes").default_open(true).show(ui, |ui| {
        ui.checkbox(&mut s.gbuffer.enabled, "gbuffer: draw geometry");
        ui.checkbox(&mut s.gbuffer.use_materials, "gbuffer: use material maps (reload scene)");
        ui.checkbox(&mut s.gbuffer.force_wireframe, "gbuffer: force wireframe");
        ui.checkbox(&mut s.shadow.enabled, "shadow");
        if s.shadow.enabled {
            ui.checkbox(&mut s.shadow.auto_refresh, "shadow: auto refresh");
            ui.add(egui::Slider::new(&mut s.shadow.frustum_size, 0.0..=200.0).text("shadow frustum size (0 = fit)"));
            ui.add(egui::Slider::new(&mut s.shadow.bias_constant, 0.0..=8.0).text("shadow bias"));
            ui.add(egui::Slider::new(&mut s.shadow.bias_slope, 0.0..=8.0).text("shadow slope bias"));
            ui.add(egui::Slider::new(&mut s.shadow.strength, 0.0..=1.0).text("shadow strength"));
            ui.add(egui::Slider::new(&mut s.shadow.pcf_radius, 0..=4).text("PCF radius"));
            ui.checkbox(&mut s.shadow.pcf_randomize, "PCF randomize");
        }
        ui.checkbox(&mut s.ssao.enabled, "ssao");
        if s.ssao.enabled {
            ui.add(egui::Slider::new(&mut s.ssao.radius, 0.05..=4.0).text("SSAO radius"));
            ui.add(egui::Slider::new(&mut s.ssao.bias, 0.0..=0.2).text("SSAO bias"));
            ui.add(egui::Slider::new(&mut s.ssao.strength, 0.1..=6.0).text("SSAO strength"));
            ui.add(egui::Slider::new(&mut s.ssao.samples, 1..=32).text("SSAO samples"));
            ui.add(egui::Slider::new(&mut s.ssao.blur_radius, 0..=8).text("SSAO blur"));
            ui.checkbox(&mut s.ssao.half_resolution, "SSAO half resolution");
        }
        ui.checkbox(&mut s.lighting.enabled, "lighting");
        ui.checkbox(&mut s.atmosphere.fog, "fog");
        if s.atmosphere.fog {
            ui.horizontal(|ui| {
                ui.label("fog colour");
                ui.color_edit_button_rgb(&mut s.atmosphere.fog_color);
            });
            ui.add(egui::Slider::new(&mut s.atmosphere.fog_density, 0.0..=0.5).logarithmic(true).text("fog density"));
            ui.add(egui::Slider::new(&mut s.atmosphere.fog_exponent, 0.5..=4.0).text("fog exponent"));
        }
        ui.checkbox(&mut s.atmosphere.rim, "rim light");
        if s.atmosphere.rim {
            ui.add(egui::Slider::new(&mut s.atmosphere.rim_multiplier, 0.0..=4.0).text("rim multiplier"));
            ui.add(egui::Slider::new(&mut s.atmosphere.rim_start, 0.0..=1.0).text("rim start"));
            ui.add(egui::Slider::new(&mut s.atmosphere.rim_end, 0.0..=1.0).text("rim end"));
        }
        ui.horizontal(|ui| {
            ui.radio_value(&mut s.lighting.shading, Shading::BlinnPhong, "Blinn-Phong");
            ui.radio_value(&mut s.lighting.shading, Shading::Phong, "Phong");
            ui.radio_value(&mut s.lighting.shading, Shading::Pbr, "PBR (metallic-roughness)");
        });
        lights_shadows_parallax(ui, s);
        ui.checkbox(&mut s.tonemap.enabled, "tonemap");
        ui.add(egui::Slider::new(&mut s.tonemap.exposure, 0.05..=8.0).logarithmic(true).text("exposure"));
        ui.add(egui::Slider::new(&mut s.tonemap.gamma, 1.0..=3.0).text("gamma"));
        ui.add(egui::Slider::new(&mut s.tonemap.contrast, 0.5..=2.0).text("contrast"));
        ui.add(egui::Slider::new(&mut s.tonemap.brightness, -0.5..=0.5).text("brightness"));
        ui.checkbox(&mut s.fxaa.enabled, "fxaa");
        if s.fxaa.enabled {
            ui.add(egui::Slider::new(&mut s.fxaa.subpixel, 0.0..=1.0).text("FXAA subpixel"));
            ui.add(egui::Slider::new(&mut s.fxaa.edge_threshold, 0.05..=0.35).text("FXAA edge threshold"));
            ui.add(egui::Slider::new(&mut s.fxaa.edge_threshold_min, 0.0..=0.1).text("FXAA edge threshold min"));
            ui.checkbox(&mut s.fxaa.show_edges, "FXAA show edges");
        }
        egui::ComboBox::from_label("operator").selected_text(format!("{:?}", s.tonemap.operator)).show_ui(ui, |ui| {
            for op in [ToneOperator::Reinhard, ToneOperator::Uncharted2, ToneOperator::Aces, ToneOperator::None] {
                ui.selectable_value(&mut s.tonemap.operator, op, format!("{op:?}"));
            }
        });
    });
}

fn view(ui: &mut egui::Ui, s: &mut RenderSettings) {
    egui::CollapsingHeader::new("Xray").default_open(false).show(ui, |ui| {
        ui.radio_value(&mut s.view, View::Final, "final");
        for c in DebugChannel::ALL {
            ui.radio_value(&mut s.view, View::Xray(c), c.name());
        }
        ui.add(egui::Slider::new(&mut s.debug_depth_range.0, 1.0..=10000.0).logarithmic(true).text("depth range"));
    });
}

fn cameras(ui: &mut egui::Ui, scene: &mut Scene) {
    egui::CollapsingHeader::new("Cameras").default_open(false).show(ui, |ui| {
        let (main, active) = (scene.main_camera, scene.active_camera);
        let mut use_cam = None;
        let mut set_main = None;
        for (i, c) in scene.cameras.iter().enumerate() {
            ui.horizontal(|ui| {
                let tag = format!("{}{} {}", if i == main { "M" } else { " " }, if i == active { "*" } else { " " }, c.name);
                ui.monospace(tag);
                if ui.small_button("Use").clicked() {
                    use_cam = Some(i);
                }
                if ui.small_button("Set Main").clicked() {
                    set_main = Some(i);
                }
            });
        }
        if let Some(i) = use_cam {
            scene.active_camera = i;
        }
        if let Some(i) = set_main {
            scene.main_camera = i;
        }
        if ui.button("Copy camera in use").clicked() {
            if let Some(c) = scene.active_camera().cloned() {
                let mut c = c;
                c.name = format!("{} copy", c.name);
                scene.cameras.push(c);
            }
        }
        if let Some(c) = scene.active_camera_mut() {
            let p = c.position;
            ui.label(format!("position {:.2} {:.2} {:.2}", p.x, p.y, p.z));
            ui.add(egui::Slider::new(&mut c.speed, 0.1..=200.0).logarithmic(true).text("speed"));
        }
    });
}

fn scene(ui: &mut egui::Ui, path: &mut String, status: &[String], actions: &mut Vec<UiAction>) {
    egui::CollapsingHeader::new("Scene").default_open(true).show(ui, |ui| {
        ui.horizontal(|ui| {
            ui.text_edit_singleline(path);
            if ui.button("LOAD").clicked() {
                actions.push(UiAction::LoadScene(PathBuf::from(path.trim())));
            }
        });
        for s in status.iter().rev().take(4) {
            ui.small(s);
        }
    });
}

fn shaders(ui: &mut egui::Ui, list: &[(String, ShaderSource)], errors: &[(String, String)], actions: &mut Vec<UiAction>) {
    egui::CollapsingHeader::new("Shaders").default_open(!errors.is_empty()).show(ui, |ui| {
        if ui.button("Recompile All").clicked() {
            actions.push(UiAction::RecompileShaders);
        }
        for (f, src) in list {
            let tag = match src {
                ShaderSource::BuiltIn => "built-in",
                ShaderSource::Reloaded(_) => "reloaded",
            };
            ui.small(format!("{f}  ({tag})"));
        }
        for (f, e) in errors {
            ui.colored_label(egui::Color32::RED, format!("{f}: {e}"));
        }
    });
}

/// Bloom, auto exposure, LUT / output curve, sky and the quality presets.
fn post(ui: &mut egui::Ui, s: &mut RenderSettings) {
    use crate::settings::{Quality, ToneOutput};
    egui::CollapsingHeader::new("Post / HDR / Sky").default_open(false).show(ui, |ui| {
        ui.horizontal(|ui| {
            ui.label("preset");
            for q in Quality::ALL {
                if ui.button(q.name()).clicked() {
                    *s = RenderSettings { view: s.view, ..RenderSettings::preset(q) };
                }
            }
        });
        ui.checkbox(&mut s.bloom.enabled, "bloom");
        if s.bloom.enabled {
            ui.add(egui::Slider::new(&mut s.bloom.threshold, 0.0..=8.0).text("bloom threshold"));
            ui.add(egui::Slider::new(&mut s.bloom.strength, 0.0..=4.0).text("bloom strength"));
            ui.add(egui::Slider::new(&mut s.bloom.passes, 1..=crate::render::passes::bloom::MAX_PASSES).text("bloom blur passes"));
            ui.checkbox(&mut s.bloom.quarter_resolution, "bloom at quarter resolution");
            ui.add(egui::Slider::new(&mut s.bloom.max_value, 1.0..=1000.0).logarithmic(true).text("bloom clamp"));
        }
        ui.checkbox(&mut s.auto_exposure.enabled, "auto exposure");
        if s.auto_exposure.enabled {
            ui.add(egui::Slider::new(&mut s.auto_exposure.key, 0.02..=1.0).logarithmic(true).text("key"));
            ui.add(egui::Slider::new(&mut s.auto_exposure.speed, 0.1..=20.0).logarithmic(true).text("adaptation speed"));
            ui.add(egui::Slider::new(&mut s.auto_exposure.min_exposure, 0.001..=1.0).logarithmic(true).text("min exposure"));
            ui.add(egui::Slider::new(&mut s.auto_exposure.max_exposure, 1.0..=100.0).logarithmic(true).text("max exposure"));
        }
        ui.checkbox(&mut s.tonemap.lut, "colour-grading LUT (identity unless loaded with --lut)");
        ui.horizontal(|ui| {
            ui.radio_value(&mut s.tonemap.output, ToneOutput::Srgb, "sRGB output");
            ui.radio_value(&mut s.tonemap.output, ToneOutput::Gamma, "pure gamma");
        });
        ui.checkbox(&mut s.sky.enabled, "sky (procedural unless an image was loaded)");
        if s.sky.enabled {
            ui.add(egui::Slider::new(&mut s.sky.sun_size_deg, 0.0..=10.0).text("sun radius (deg)"));
            ui.add(egui::Slider::new(&mut s.sky.sun_intensity, 0.0..=100.0).logarithmic(true).text("sun intensity"));
            ui.add(egui::Slider::new(&mut s.sky.texture_intensity, 0.1..=10.0).logarithmic(true).text("sky image intensity"));
            ui.add(egui::Slider::new(&mut s.sky.rotation_deg, -180.0..=180.0).text("sky image rotation"));
        }
    });
}

/// Light culling, cascaded shadows and parallax mapping (issue #4, second half).
fn lights_shadows_parallax(ui: &mut egui::Ui, s: &mut RenderSettings) {
    use crate::settings::LightCulling;
    ui.horizontal(|ui| {
        ui.label("light culling");
        ui.radio_value(&mut s.light_culling.mode, LightCulling::Auto, "auto");
        ui.radio_value(&mut s.light_culling.mode, LightCulling::Tiled, "tiled");
        ui.radio_value(&mut s.light_culling.mode, LightCulling::Off, "off");
    });
    ui.add(egui::Slider::new(&mut s.light_culling.cutoff, 0.0..=0.1).logarithmic(true).text("light range cutoff"));
    ui.add(egui::Slider::new(&mut s.light_culling.heat_max, 1..=256).text("tile heat map max"));
    if s.shadow.enabled {
        ui.checkbox(&mut s.cascades.enabled, "cascaded shadow maps");
        if s.cascades.enabled {
            ui.add(egui::Slider::new(&mut s.cascades.count, 1..=4).text("cascades"));
            ui.add(egui::Slider::new(&mut s.cascades.lambda, 0.0..=1.0).text("split lambda"));
            ui.add(egui::Slider::new(&mut s.cascades.max_distance, 0.0..=500.0).text("shadow distance (0 = scene)"));
            ui.add(egui::Slider::new(&mut s.cascades.resolution, 256..=4096).text("cascade resolution"));
            ui.add(egui::Slider::new(&mut s.cascades.blend, 0.0..=0.5).text("cascade blend"));
            ui.checkbox(&mut s.cascades.snap, "snap to texels");
        }
    }
    ui.checkbox(&mut s.parallax.enabled, "parallax mapping");
    if s.parallax.enabled {
        ui.add(egui::Slider::new(&mut s.parallax.scale, 0.0..=4.0).text("parallax scale"));
        ui.add(egui::Slider::new(&mut s.parallax.min_steps, 1..=64).text("parallax min steps"));
        ui.add(egui::Slider::new(&mut s.parallax.max_steps, 1..=256).text("parallax max steps"));
        ui.add(egui::Slider::new(&mut s.parallax.refinement_steps, 0..=16).text("parallax refinement"));
    }
}
/// Voxel volume passes (volume_march / volume_accum / voxel_raster).
fn voxels(ui: &mut egui::Ui, s: &mut RenderSettings) {
    use crate::settings::{TransferFunction, VoxelRenderMode};
    egui::CollapsingHeader::new("Voxels").default_open(false).show(ui, |ui| {
        let v = &mut s.voxel;
        ui.horizontal(|ui| {
            ui.radio_value(&mut v.mode, VoxelRenderMode::Off, "off");
            ui.radio_value(&mut v.mode, VoxelRenderMode::Cubes, "cubes");
            ui.radio_value(&mut v.mode, VoxelRenderMode::RayMarch, "ray march");
        });
        super::volume_panel::scalar_volumes(ui, v);
        ui.add(egui::Slider::new(&mut v.max_steps, 16..=4096).logarithmic(true).text("max steps"));
        ui.add(egui::Slider::new(&mut v.step_size, 0.05..=8.0).logarithmic(true).text("projection step (voxels)"));
        ui.add(egui::Slider::new(&mut v.iso, 0.0..=1.0).text("iso value"));
        egui::ComboBox::from_label("transfer function").selected_text(format!("{:?}", v.transfer)).show_ui(ui, |ui| {
            for t in TransferFunction::ALL {
                ui.selectable_value(&mut v.transfer, t, format!("{t:?}"));
            }
        });
        ui.add(egui::Slider::new(&mut v.ramp_start, 0.0..=1.0).text("opacity ramp start"));
        ui.add(egui::Slider::new(&mut v.ramp_end, 0.0..=1.0).text("opacity ramp end"));
        ui.add(egui::Slider::new(&mut v.max_opacity, 0.0..=1.0).text("max opacity / voxel"));
        ui.add(egui::Slider::new(&mut v.cube_scale, 0.05..=1.0).text("cube scale"));
        ui.checkbox(&mut v.show_normals, "show normals as colour");
    });
}

/// GPU voxel source: the scene's meshes voxelized on the GPU inside the frame.
fn gpu_voxels(ui: &mut egui::Ui, s: &mut RenderSettings, actions: &mut Vec<UiAction>) {
    egui::CollapsingHeader::new("GPU voxelization").default_open(false).show(ui, |ui| {
        let g = &mut s.gpu_voxels;
        ui.checkbox(&mut g.enabled, "voxelize the scene's meshes (drawn with the voxel mode)");
        ui.add(egui::Slider::new(&mut g.resolution, 8..=1024).logarithmic(true).text("resolution (longest side)"));
        ui.checkbox(&mut g.auto_refresh, "auto-refresh (every frame)");
        ui.checkbox(&mut g.hide_meshes, "voxels only (hide the meshes)");
        if ui.add_enabled(g.enabled && !g.auto_refresh, egui::Button::new("Re-voxelize")).clicked() {
            actions.push(UiAction::Revoxelize);
        }
    });
}

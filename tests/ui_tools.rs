//! The developer tools without a GPU (egui_kittest): each tool opens from the menu bar, and an
//! edit made through accesskit queries (clicks, keyboard on a focused slider) changes the
//! settings or the scene it shows. Also the Settings menu's Save / Load and the saved layout.
use egui::accesskit::Role;
use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use voxen::scene::{demo::demo_scene, LightKind, Scene};
use voxen::settings::RenderSettings;
use voxen::ui::model::{ToolModel, UiAction};
use voxen::ui::tools::ToolBox;

struct State {
    tools: ToolBox,
    settings: RenderSettings,
    scene: Scene,
    path: String,
    status: Vec<String>,
    actions: Vec<UiAction>,
}

fn harness() -> Harness<'static, State> {
    let state = State { tools: ToolBox::default(), settings: RenderSettings::default(), scene: demo_scene(), path: "demo".into(), status: Vec::new(), actions: Vec::new() };
    let mut h = Harness::builder().with_size(egui::vec2(1600.0, 1400.0)).build_ui_state(
        |ui, s: &mut State| {
            let State { tools, settings, scene, path, status, actions } = s;
            let mut m = ToolModel {
                fps: 60.0,
                frame_ms: 16.7,
                device: "test",
                gpu_timings: &[],
                cpu_timings: &[],
                culled: &[],
                draws: 0,
                instances: 0,
                settings,
                scene,
                scene_path: path,
                status,
                shaders: Vec::new(),
                shader_errors: Vec::new(),
                validation_errors: 0,
                actions,
                graph: None,
                graph_capture: false,
            };
            tools.show(ui, &mut m);
        },
        state,
    );
    // Start with every window closed: each test opens what it uses from the menu.
    h.state_mut().tools.set_open(&[]);
    h.run();
    h
}

/// Clicks the Tools menu's checkbox of `name` (opening the menu first, closing it after).
fn toggle(h: &mut Harness<'static, State>, name: &str) {
    menu(h, "Tools", name);
    h.get_by_role_and_label(Role::CheckBox, name).click_accesskit();
    h.run();
    if h.query_by_role_and_label(Role::CheckBox, name).is_some() {
        h.get_by_role_and_label(Role::Button, "Tools").click_accesskit();
        h.run();
    }
}

/// Opens the menu `title` unless the widget labelled `inside` is already shown.
fn menu(h: &mut Harness<'static, State>, title: &str, inside: &str) {
    if h.query_by_label(inside).is_none() || title == "Tools" && h.query_by_role_and_label(Role::CheckBox, inside).is_none() {
        h.get_by_role_and_label(Role::Button, title).click_accesskit();
        h.run();
    }
}

/// Opens a tool through the Tools menu.
fn open(h: &mut Harness<'static, State>, name: &str) {
    toggle(h, name);
    assert!(h.state().tools.is_open(name), "{name} did not open from the menu");
}

/// Presses the right arrow on a focused slider (one step up).
fn slider_up(h: &mut Harness<'static, State>, label: &str) {
    h.get_by_role_and_label(Role::Slider, label).focus();
    h.run();
    h.key_press(egui::Key::ArrowRight);
    h.run();
}

#[test]
fn every_tool_opens_and_closes_from_the_menu() {
    let mut h = harness();
    let names = h.state().tools.names();
    assert_eq!(names.len(), 16, "{names:?}");
    for name in names {
        open(&mut h, name);
        // The window is there: its title is shown.
        assert!(h.query_all_by_label(name).count() >= 1, "no window titled {name}");
        toggle(&mut h, name);
        assert!(!h.state().tools.is_open(name), "{name} did not close");
    }
}

#[test]
fn effects_edit_the_settings() {
    let mut h = harness();
    open(&mut h, "Effects");
    let before = h.state().settings.ssao.samples;
    slider_up(&mut h, "SSAO samples");
    assert_eq!(h.state().settings.ssao.samples, before + 1);
    h.get_by_role_and_label(Role::CheckBox, "fog").click_accesskit();
    h.run();
    assert!(h.state().settings.atmosphere.fog);
    // The fog parameters appear once fog is on, with the range from settings::ranges.
    slider_up(&mut h, "fog exponent");
    assert!(h.state().settings.atmosphere.fog_exponent > 2.0);
    // Image-based lighting and its intensity (added with IBL).
    h.get_by_role_and_label(Role::CheckBox, "image-based lighting").click_accesskit();
    h.run();
    assert!(h.state().settings.ibl.enabled);
    let before = h.state().settings.ibl.intensity;
    slider_up(&mut h, "IBL intensity");
    assert!(h.state().settings.ibl.intensity > before);
}

#[test]
fn rendering_xray_and_hdr_edit_the_settings() {
    let mut h = harness();
    open(&mut h, "Rendering");
    h.get_by_role_and_label(Role::CheckBox, "force wireframe").click_accesskit();
    h.run();
    assert!(h.state().settings.gbuffer.force_wireframe);
    open(&mut h, "Xray");
    h.get_by_role_and_label(Role::RadioButton, "normal").click_accesskit();
    h.run();
    assert_eq!(h.state().settings.view, voxen::settings::View::Xray(voxen::settings::DebugChannel::Normal));
    open(&mut h, "HDR & Color");
    h.get_by_role_and_label(Role::RadioButton, "pure gamma").click_accesskit();
    h.run();
    assert_eq!(h.state().settings.tonemap.output, voxen::settings::ToneOutput::Gamma);
}

#[test]
fn lights_new_edit_delete() {
    let mut h = harness();
    open(&mut h, "Lights");
    let n = h.state().scene.lights.len();
    h.get_by_role_and_label(Role::Button, "New Spot").click_accesskit();
    h.run();
    let lights = &h.state().scene.lights;
    assert_eq!(lights.len(), n + 1);
    assert!(matches!(lights[n].kind, LightKind::Spot { .. }));
    assert!(!lights[n].casts_shadow);
    h.get_by_role_and_label(Role::CheckBox, "casts shadows").click_accesskit();
    h.run();
    assert!(h.state().scene.lights[n].casts_shadow, "the new (selected) light's field was not edited");
    let before = h.state().scene.lights[n].intensity;
    slider_up(&mut h, "intensity");
    assert!(h.state().scene.lights[n].intensity > before);
    h.get_by_role_and_label(Role::Button, "Delete").click_accesskit();
    h.run();
    assert_eq!(h.state().scene.lights.len(), n);
}

#[test]
fn material_edits_change_the_scene_and_ask_for_an_upload() {
    let mut h = harness();
    assert!(!h.state().scene.materials.is_empty());
    open(&mut h, "Materials");
    let before = h.state().scene.materials[0].clone();
    h.get_by_role_and_label(Role::CheckBox, "wireframe").click_accesskit();
    h.run();
    assert_eq!(h.state().scene.materials[0].wireframe, !before.wireframe);
    assert!(h.state().actions.contains(&UiAction::MaterialsChanged));
    h.state_mut().actions.clear();
    slider_up(&mut h, "roughness");
    assert!(h.state().scene.materials[0].roughness > before.roughness);
    assert!(h.state().actions.contains(&UiAction::MaterialsChanged));
    // Without an edit, no upload is asked for.
    h.state_mut().actions.clear();
    h.run();
    assert!(h.state().actions.is_empty(), "{:?}", h.state().actions);
}

#[test]
fn cameras_new_use_main_delete() {
    let mut h = harness();
    open(&mut h, "Cameras");
    let n = h.state().scene.cameras.len();
    h.get_by_role_and_label(Role::Button, "New camera").click_accesskit();
    h.run();
    assert_eq!(h.state().scene.cameras.len(), n + 1);
    assert_eq!(h.state().scene.active_camera, n, "the new camera is in use");
    h.get_by_role_and_label(Role::Button, &format!("Set Main {n}")).click_accesskit();
    h.run();
    assert_eq!(h.state().scene.main_camera, n);
    h.get_by_role_and_label(Role::Button, "Use 0").click_accesskit();
    h.run();
    assert_eq!(h.state().scene.active_camera, 0);
    h.get_by_role_and_label(Role::RadioButton, "orthographic").click_accesskit();
    h.run();
    assert!(matches!(h.state().scene.cameras[0].projection, voxen::scene::Projection::Orthographic { .. }));
    h.get_by_role_and_label(Role::Button, &format!("Delete {n}")).click_accesskit();
    h.run();
    assert_eq!(h.state().scene.cameras.len(), n);
    assert_eq!(h.state().scene.main_camera, 0, "the main camera was deleted: camera 0 is main");
}

#[test]
fn scene_tool_clear_and_node_selection() {
    let mut h = harness();
    open(&mut h, "Scene");
    h.get_by_role_and_label(Role::Button, "Clear").click_accesskit();
    h.run();
    assert!(h.state().actions.contains(&UiAction::ClearScene));
    h.get_by_role_and_label(Role::Button, "LOAD").click_accesskit();
    h.run();
    assert!(h.state().actions.contains(&UiAction::LoadScene("demo".into())));
}

#[test]
fn settings_menu_saves_and_loads() {
    let dir = std::env::temp_dir().join(format!("voxen_test_{}_ui_settings", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("s.toml");
    let mut h = harness();
    h.state_mut().tools.settings_path = file.to_str().unwrap().into();
    h.state_mut().settings.ssao.samples = 9;
    menu(&mut h, "Settings", "Save");
    h.get_by_role_and_label(Role::Button, "Save").click_accesskit();
    h.run();
    assert_eq!(voxen::settings::file::load(&file).unwrap(), h.state().settings);
    h.state_mut().settings.ssao.samples = 3;
    menu(&mut h, "Settings", "Load");
    h.get_by_role_and_label(Role::Button, "Load").click_accesskit();
    h.run();
    assert_eq!(h.state().settings.ssao.samples, 9);
    std::fs::write(&file, "[ssao]\nsamples = 99\n").unwrap();
    menu(&mut h, "Settings", "Load");
    h.get_by_role_and_label(Role::Button, "Load").click_accesskit();
    h.run();
    assert_eq!(h.state().settings.ssao.samples, 9, "a bad file leaves the settings as they were");
    let last = h.state().status.last().cloned().unwrap_or_default();
    assert!(last.contains("s.toml") && last.contains("ssao.samples = 99"), "{last}");
}

#[test]
fn layout_round_trips_open_tools_and_window_positions() {
    let dir = std::env::temp_dir().join(format!("voxen_test_{}_ui_layout", std::process::id()));
    let file = dir.join("nested/ui-layout.json");
    let mut h = harness();
    open(&mut h, "Lights");
    let id = egui::Id::new(("voxen.tool", "Lights"));
    // Move the window so the restored position is not just the default one.
    let start = h.ctx.memory(|m| m.area_rect(id)).expect("the Lights window has an area").min;
    let grab = start + egui::vec2(60.0, 10.0);
    h.drag_at(grab);
    h.run();
    h.hover_at(grab + egui::vec2(100.0, 80.0));
    h.run();
    h.hover_at(grab + egui::vec2(284.0, 184.0));
    h.run();
    h.drop_at(grab + egui::vec2(284.0, 184.0));
    h.run();
    let rect = h.ctx.memory(|m| m.area_rect(id)).expect("the Lights window has an area");
    assert_eq!(rect.min, start + egui::vec2(284.0, 184.0), "dragging the title bar did not move the window");
    open(&mut h, "Profiler");
    voxen::ui::layout::save(&file, &h.ctx, &h.state().tools).unwrap();
    let ctx = egui::Context::default();
    let mut tools = ToolBox::default();
    assert!(voxen::ui::layout::load(&file, &ctx, &mut tools).unwrap());
    let mut open = tools.open_names();
    open.sort();
    assert_eq!(open, ["Lights", "Profiler"]);
    // The position is in the area state; the size comes back through the window's resize
    // state when the window is next shown.
    assert_eq!(ctx.memory(|m| m.area_rect(id)).map(|r| r.min), Some(rect.min), "window position not restored");
    // A missing file is a first run; a malformed one is an error naming the file.
    assert!(!voxen::ui::layout::load(&dir.join("none.json"), &ctx, &mut tools).unwrap());
    std::fs::write(&file, "{\"open\": 3}").unwrap();
    let e = voxen::ui::layout::load(&file, &ctx, &mut tools).unwrap_err().to_string();
    assert!(e.contains("ui-layout.json") && e.contains("open"), "{e}");
}

#[test]
fn shadow_map_voxelizer_and_volume_edit_the_settings() {
    let mut h = harness();
    open(&mut h, "ShadowMap");
    h.get_by_role_and_label(Role::CheckBox, "PCF randomize").click_accesskit();
    h.run();
    assert!(h.state().settings.shadow.pcf_randomize);
    slider_up(&mut h, "shadow strength");
    assert!(h.state().settings.shadow.strength > 0.85);
    open(&mut h, "Voxelizer");
    h.get_by_role_and_label(Role::CheckBox, "auto-refresh (every frame)").click_accesskit();
    h.run();
    assert!(h.state().settings.gpu_voxels.auto_refresh);
    open(&mut h, "Volume");
    h.get_by_role_and_label(Role::RadioButton, "cubes").click_accesskit();
    h.run();
    assert_eq!(h.state().settings.voxel.mode, voxen::settings::VoxelRenderMode::Cubes);
}

#[test]
fn volume_editor_drags_opacity_points_over_the_value_histogram() {
    let mut h = harness();
    // A scalar volume: one voxel 0, the lower half 0.25, the upper half 1 (normalised as is).
    let g = voxen::voxel::grid::DensityGrid::from_fn([8, 8, 8], |p| if p == [0, 0, 0] { 0.0 } else if p[1] < 4 { 0.25 } else { 1.0 });
    let v = voxen::scene::SceneVolume::from_density("ramp", &g, glam::DVec3::ZERO, glam::DVec3::ONE).expect("volume");
    let bins = voxen::ui::tf_editor::histogram(&v).expect("scalar");
    assert_eq!(bins.len(), voxen::ui::tf_editor::HISTOGRAM_BINS);
    assert_eq!((bins[0], bins[32], bins[127], bins.iter().sum::<u32>()), (1, 255, 256, 512), "value histogram");
    h.state_mut().scene.volumes.push(v);
    open(&mut h, "Volume");
    h.get_by_label("transfer function editor").click_accesskit();
    h.run();
    // The default ramp: opacity 0 at 0.05 and 1 at 0.8. Drag the first point right and up.
    let start = h.get_by_label("opacity point 1").rect().center();
    h.hover_at(start);
    h.run();
    h.drag_at(start);
    h.run();
    for k in 1..=4 {
        h.hover_at(start + egui::vec2(10.0 * k as f32, -8.0 * k as f32));
        h.run();
    }
    h.drop_at(start + egui::vec2(40.0, -32.0));
    h.run();
    let edited = |h: &Harness<'static, State>| {
        h.state().actions.iter().rev().find_map(|a| match a {
            UiAction::SetTransferFunction(tf) => Some(tf.clone()),
            _ => None,
        })
    };
    let tf = edited(&h).expect("the drag sent a transfer function");
    let p = tf.opacity[0];
    assert!(p.value > 0.07 && p.value < tf.opacity[1].value, "value not dragged right: {p:?}");
    assert!(p.opacity > 0.15 && p.opacity < 0.4, "opacity not dragged up: {p:?}");
    // Add a point, then remove it with a secondary click.
    h.get_by_role_and_label(Role::Button, "add opacity point").click_accesskit();
    h.run();
    assert_eq!(edited(&h).expect("added").opacity.len(), 3);
    h.get_by_label("opacity point 3").click_secondary();
    h.run();
    assert_eq!(edited(&h).expect("removed").opacity.len(), 2);
}

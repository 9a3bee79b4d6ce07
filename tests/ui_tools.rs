//! The developer tools without a GPU (egui_kittest): each tool opens from the menu bar, and an
//! edit made through accesskit queries (clicks, keyboard on a focused slider) changes the
//! settings or the scene it shows. Also the Settings menu's Save / Load and the saved layout.
use egui::accesskit::Role;
use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use voxen::graph::{compile, Graph, GraphReport, ImageDesc, PassId, SizeClass};
use voxen::scene::{demo::demo_scene, LightKind, Scene};
use voxen::vk::{raw as vk, Access, PassKind};
use voxen::settings::RenderSettings;
use voxen::ui::model::{ToolModel, UiAction};
use voxen::ui::tools::ToolBox;

struct State {
    tools: ToolBox,
    settings: RenderSettings,
    scene: Scene,
    /// What the viewer bumps when it replaces the scene.
    generation: u64,
    path: String,
    status: Vec<String>,
    actions: Vec<UiAction>,
    /// What the Profiler shows: per-pass GPU ms and the captured graph.
    timings: Vec<(PassId, f64)>,
    graph: Option<GraphReport>,
    /// What the Shaders tool lists.
    shaders: Vec<(String, voxen::shaders::ShaderSource)>,
    shader_dir: Option<std::path::PathBuf>,
    /// What the renderer reports: instances in total and inside the main camera's frustum, the
    /// GPU voxelizer's grid.
    instances: usize,
    visible: usize,
    grid: Option<voxen::voxel::voxelize::GridMapping>,
    /// The Voxel edit tool's brush and what the viewer reports of the edited world.
    voxel_edit: voxen::voxel::edit::EditorState,
}

fn harness() -> Harness<'static, State> {
    let state = State {
        tools: ToolBox::default(),
        settings: RenderSettings::default(),
        scene: demo_scene(),
        generation: 0,
        path: "demo".into(),
        status: Vec::new(),
        actions: Vec::new(),
        timings: Vec::new(),
        graph: None,
        shaders: Vec::new(),
        shader_dir: None,
        instances: 0,
        visible: 0,
        grid: None,
        voxel_edit: Default::default(),
    };
    let mut h = Harness::builder().with_size(egui::vec2(1600.0, 1400.0)).build_ui_state(
        |ui, s: &mut State| {
            let State { tools, settings, scene, generation, path, status, actions, timings, graph, shaders, shader_dir, instances, visible, grid, voxel_edit } = s;
            let mut m = ToolModel {
                fps: 60.0,
                frame_ms: 16.7,
                device: "test",
                gpu_timings: timings,
                cpu_timings: &[],
                culled: &[],
                draws: 0,
                instances: *instances,
                visible_instances: *visible,
                voxelizer_grid: *grid,
                settings,
                scene,
                scene_generation: *generation,
                scene_path: path,
                status,
                shaders: shaders.clone(),
                shader_errors: Vec::new(),
                shader_dir: shader_dir.clone(),
                validation_errors: 0,
                actions,
                graph: graph.as_ref(),
                graph_capture: graph.is_some(),
                voxel_edit,
                shadow_preview: None,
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

/// Presses at `from`, moves `dist` points along `dir` in 10-point steps, releases there.
fn drag_along(h: &mut Harness<'static, State>, from: egui::Pos2, dir: egui::Vec2, dist: f32) {
    h.hover_at(from);
    h.run();
    h.drag_at(from);
    h.run();
    for s in 1..(dist / 10.0).ceil() as i32 {
        h.hover_at(from + dir * (10.0 * s as f32));
        h.run();
    }
    h.drop_at(from + dir * dist);
    h.run();
}

/// Presses the right arrow on a focused slider (one step up).
fn slider_up(h: &mut Harness<'static, State>, label: &str) {
    h.get_by_role_and_label(Role::Slider, label).focus();
    h.run();
    h.key_press(egui::Key::ArrowRight);
    h.run();
}

/// A click at `p`: hover, press and release, one frame each.
fn click(h: &mut Harness<'static, State>, p: egui::Pos2) {
    h.hover_at(p);
    h.run();
    h.drag_at(p);
    h.run();
    h.drop_at(p);
    h.run();
}

#[test]
fn every_tool_opens_and_closes_from_the_menu() {
    let mut h = harness();
    let names = h.state().tools.names();
    assert_eq!(names.len(), 17, "{names:?}");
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
    // The split screen: off by default; its position slider shows once it is on.
    assert!(!h.state().settings.debug.split_enabled);
    assert!(h.query_by_role_and_label(Role::Slider, "split (final | channel)").is_none());
    h.get_by_role_and_label(Role::CheckBox, "split screen (final | channel)").click_accesskit();
    h.run();
    assert!(h.state().settings.debug.split_enabled);
    slider_up(&mut h, "split (final | channel)");
    assert!(h.state().settings.debug.split > 0.5, "{}", h.state().settings.debug.split);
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
    // The voxelizer volume in front of the main camera, and its size.
    assert!(h.query_by_role_and_label(Role::Slider, "voxelizer volume size").is_none());
    h.get_by_role_and_label(Role::RadioButton, "in front of the main camera").click_accesskit();
    h.run();
    assert_eq!(h.state().settings.gpu_voxels.placement, voxen::settings::VoxelizerPlacement::InFrontOfCamera);
    slider_up(&mut h, "voxelizer volume size");
    assert!(h.state().settings.gpu_voxels.volume_size > 10.0, "{}", h.state().settings.gpu_voxels.volume_size);
    open(&mut h, "Volume");
    h.get_by_role_and_label(Role::RadioButton, "cubes").click_accesskit();
    h.run();
    assert_eq!(h.state().settings.voxel.mode, voxen::settings::VoxelRenderMode::Cubes);
}

/// The Profiler lists each pass's GPU memory from the captured graph (here a 64x32 RGBA16F
/// image, 16 KiB, made by the one live pass), and says how to get it when nothing is captured.
#[test]
fn profiler_shows_gpu_memory_per_pass() {
    let mut h = harness();
    open(&mut h, "Profiler");
    assert!(h.query_by_label_contains("turn on capture").is_some(), "no hint without a captured graph");
    let mut g = Graph::new(vk::Extent2D { width: 64, height: 32 });
    let mut a = g.create("a", ImageDesc::rgba16f(SizeClass::FULL));
    g.pass(PassId::Other("make_a"), PassKind::Graphics).color(&mut a, Some([0.0; 4])).finish();
    g.export(&a, Access::Sampled);
    let c = compile(g.resources(), g.passes(), g.exports(), g.output).expect("compile");
    let report = GraphReport::new(&g, &c);
    h.state_mut().graph = Some(report);
    h.state_mut().timings = vec![(PassId::Other("make_a"), 0.25)];
    h.run();
    assert!(h.query_by_label("make_a").is_some(), "the pass row is missing");
    assert!(h.query_by_label("16.0 KiB").is_some(), "the pass's memory is not shown");
    assert!(h.query_by_label_contains("graph-owned memory: 16.0 KiB").is_some(), "no total");
}

/// A click on the 3D view (not on a window) selects the node under the cursor, as
/// `scene::pick` finds it along the camera's ray, outlines its bounds, and opens it in the Scene
/// tool; a click on empty space clears the selection.
#[test]
fn clicking_the_view_picks_a_node_outlines_it_and_its_gizmo_moves_it() {
    let mut h = harness();
    let screen = h.ctx.viewport_rect();
    let cam = h.state().scene.active_camera().cloned().expect("the demo has a camera");
    let grid = (2..20).flat_map(|j| (1..20).map(move |i| egui::pos2(screen.width() * i as f32 / 20.0, screen.height() * j as f32 / 20.0)));
    let (mut hit, mut miss) = (None, None);
    for p in grid {
        match voxen::ui::viewport::pick_at(&cam, &h.state().scene, screen, p) {
            Some(k) if hit.is_none() => hit = Some((p, k)),
            None if miss.is_none() => miss = Some(p),
            _ => {}
        }
    }
    let ((p, expected), empty) = (hit.expect("the demo shows a mesh somewhere"), miss.expect("and sky somewhere"));
    click(&mut h, p);
    assert_eq!(h.state().tools.selected_node(), Some(expected.node), "clicked at {p:?}");
    assert!(h.state().status.iter().any(|s| s.starts_with(&format!("picked node {}", expected.node))), "{:?}", h.state().status);
    h.run();
    let outline = egui::Color32::from_rgb(255, 190, 40);
    let lines = h.output().shapes.iter().filter(|s| matches!(&s.shape, egui::Shape::LineSegment { stroke, .. } if stroke.color == outline)).count();
    assert_eq!(lines, 12, "the selected node's box is outlined");
    open(&mut h, "Scene");
    let name = h.state().scene.nodes[expected.node].name.clone();
    assert!(h.query_by_label(&format!("node {}: {name} (local transform)", expected.node)).is_some(), "the Scene tool shows the picked node");
    // Dragging the gizmo's X arrow 60 points along itself moves the node along world X so that
    // the arrow stays under the cursor; the press is not a pick (the selection stays).
    let n = expected.node;
    toggle(&mut h, "Scene");
    let handles = voxen::ui::gizmo::Gizmo::handles(&cam, &h.state().scene, screen, n);
    let &(_, a, b) = handles.iter().find(|(k, _, _)| *k == 0).expect("an X arrow on screen");
    let before = voxen::scene::pick::node_world(&h.state().scene, n).unwrap().w_axis.truncate();
    let dir = (b - a).normalized();
    let grab = a + (b - a) * 0.6;
    drag_along(&mut h, grab, dir, 60.0);
    assert_eq!(h.state().tools.selected_node(), Some(n), "the drag re-picked");
    let after = voxen::scene::pick::node_world(&h.state().scene, n).unwrap().w_axis.truncate();
    let moved = after - before;
    assert!(moved.x > 0.0 && moved.y.abs() < 1e-9 && moved.z.abs() < 1e-9, "moved {moved}");
    // The grabbed point of the axis is under the cursor again: the ray through the drop point
    // meets the X line through the start origin where the node has moved the grabbed point.
    let aspect = screen.width() / screen.height();
    let on_axis = |p: egui::Pos2| {
        let (o, d) = voxen::scene::pick::camera_ray(&cam, aspect, voxen::ui::viewport::ndc(screen, p)).unwrap();
        voxen::ui::gizmo::closest_on_axis(before, glam::DVec3::X, o, d).unwrap()
    };
    let followed = on_axis(grab + dir * 60.0) - on_axis(grab);
    assert!((moved.x - followed).abs() < 1e-6 * followed.abs().max(1.0), "moved {} along x, the cursor {followed}", moved.x);
    // (The Scene tool is closed so that its window does not cover the empty spot.)
    click(&mut h, empty);
    assert_eq!(h.state().tools.selected_node(), None, "a click on the sky clears the selection at {empty:?}");
}

/// Sets the `index`-th spin button (DragValue) of the UI to `v` through accesskit.
fn set_spin(h: &mut Harness<'static, State>, index: usize, v: f64) {
    use egui::accesskit::{Action, ActionData, ActionRequest};
    use egui_kittest::kittest::NodeT;
    let (target_node, target_tree) = {
        let spins: Vec<_> = h.query_all_by_role(Role::SpinButton).collect();
        assert!(spins.len() > index, "only {} spin buttons", spins.len());
        spins[index].accesskit_node().locate()
    };
    h.event(egui::Event::AccessKitActionRequest(ActionRequest { target_node, target_tree, action: Action::SetValue, data: Some(ActionData::NumericValue(v)) }));
    h.run();
}

/// The Scene tool's reversible transformations (as the original): a step about the world
/// origin moves the model's instances, Clear transformations puts them back exactly.
#[test]
fn scene_tool_reversible_transformations_and_clear() {
    let mut h = harness();
    assert_eq!(h.state().scene.models.len(), 1, "the test expects the demo's one model (its tree open)");
    let before: Vec<_> = h.state().scene.instances().iter().map(|i| i.world).collect();
    let base = h.state().scene.models[0].base;
    open(&mut h, "Scene");
    // Spin buttons in order: base translation, rotation, scale (9), then move x y z.
    set_spin(&mut h, 9, 2.0);
    set_spin(&mut h, 11, -1.0);
    h.get_by_role_and_label(Role::Button, "Apply").click_accesskit();
    h.run();
    let moved: Vec<_> = h.state().scene.instances().iter().map(|i| i.world).collect();
    for (a, b) in before.iter().zip(&moved) {
        let d = b.w_axis.truncate() - a.w_axis.truncate();
        assert!((d - glam::DVec3::new(2.0, 0.0, -1.0)).length() < 1e-9, "instance moved by {d}");
    }
    assert_eq!(h.state().scene.models[0].base, base, "the base is untouched");
    h.get_by_role_and_label(Role::Button, "Clear transformations").click_accesskit();
    h.run();
    let back: Vec<_> = h.state().scene.instances().iter().map(|i| i.world).collect();
    assert_eq!(back, before, "Clear restores every instance exactly");
}

/// With the Lights tool open, each enabled light has an icon over the view, and the selected
/// point light's gizmo moves it: dragging the Y arrow up raises its world position only in y.
#[test]
fn light_icons_and_the_light_gizmo() {
    let mut h = harness();
    open(&mut h, "Lights");
    h.get_by_role_and_label(Role::Button, "New Point WS").click_accesskit();
    h.run();
    h.run();
    let i = h.state().scene.lights.len() - 1;
    let cam = h.state().scene.active_camera().cloned().unwrap();
    let pos = |h: &Harness<'static, State>| voxen::ui::light_helpers::light_position(&h.state().scene.lights[i], &cam).unwrap();
    let before = pos(&h);
    let screen = h.ctx.viewport_rect();
    let discs = |h: &Harness<'static, State>| h.output().shapes.iter().filter(|s| matches!(&s.shape, egui::Shape::Circle(c) if c.radius == voxen::ui::light_helpers::ICON)).count();
    // (Every light of the demo, and the new one, is in front of its camera.)
    let enabled = h.state().scene.lights.iter().filter(|l| l.enabled).count();
    assert_eq!(discs(&h), enabled, "one icon per enabled light");
    let handles = voxen::ui::gizmo::Gizmo::handles_at(&cam, screen, before);
    let &(_, a, b) = handles.iter().find(|(k, _, _)| *k == 1).expect("a Y arrow on screen");
    let (dir, grab) = ((b - a).normalized(), a + (b - a) * 0.7);
    drag_along(&mut h, grab, dir, 40.0);
    let moved = pos(&h) - before;
    assert!(moved.y > 0.0 && moved.x.abs() < 1e-9 && moved.z.abs() < 1e-9, "moved {moved}");
    assert_eq!(h.state().tools.selected_node(), None, "dragging the light's gizmo is not a pick");
}

/// The Shaders tool: a Reload and an Open per file when there is a source folder (asking the
/// viewer to recompile that file / open it in the editor), none without one.
#[test]
fn shaders_tool_reloads_and_opens_one_file() {
    let mut h = harness();
    h.state_mut().shaders = vec![("a.frag".into(), voxen::shaders::ShaderSource::BuiltIn), ("b.comp".into(), voxen::shaders::ShaderSource::BuiltIn)];
    open(&mut h, "Shaders");
    assert!(h.query_by_label_contains("built-in shaders only").is_some());
    assert!(h.query_by_label("Open").is_none(), "nothing to open without sources");
    h.state_mut().shader_dir = Some("/src/shaders".into());
    h.run();
    let reload: Vec<_> = h.query_all_by_role_and_label(Role::Button, "Reload").collect();
    assert_eq!(reload.len(), 2);
    reload[1].click_accesskit();
    h.run();
    h.query_all_by_role_and_label(Role::Button, "Open").next().expect("an Open button").click_accesskit();
    h.run();
    let a = &h.state().actions;
    assert!(a.contains(&UiAction::ReloadShader("b.comp".into())), "{a:?}");
    assert!(a.contains(&UiAction::OpenShader("/src/shaders/a.frag".into())), "{a:?}");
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

/// A scene with one generated 200x100 texture (two colour halves), one still streaming in, and
/// a material using both (base colour and normal map).
fn thumbnail_scene(name: &str) -> Scene {
    let mut s = Scene::new(name);
    let (w, h) = (200u32, 100u32);
    let px: Vec<u8> = (0..w * h).flat_map(|i| if i % w < w / 2 { [255, 0, 0, 255] } else { [0, 0, 255, 255] }).collect();
    s.textures = vec![Some(voxen::scene::TextureData::new("halves", w, h, px).unwrap()), None];
    let mut mat = voxen::scene::Material { name: "painted".into(), ..Default::default() };
    mat.maps.base_color = Some(voxen::scene::TextureRef::new(0, true));
    mat.maps.normal = Some(voxen::scene::TextureRef::new(1, false));
    s.materials = vec![mat];
    s
}

#[test]
fn textures_and_materials_show_thumbnails_cached_per_scene() {
    let mut h = harness();
    h.state_mut().scene = thumbnail_scene("a");
    h.state_mut().generation = 1;
    open(&mut h, "Textures");
    // The loaded texture has an image widget; the streaming one says so.
    h.get_by_role_and_label(Role::Image, "thumbnail 0: halves");
    assert_eq!(h.query_all_by_label_contains("thumbnail ").count(), 1, "only the loaded texture has a thumbnail");
    assert!(h.query_all_by_label("loading").count() >= 1, "the streaming texture is not shown as loading");
    assert_eq!(voxen::ui::thumbnails::cached(&h.ctx), (1, 1), "one thumbnail per loaded scene texture");
    // Downsampled to at most 128 px with the aspect kept (and served from the cache).
    let thumb = voxen::ui::thumbnails::thumbnail(&h.ctx, &h.state().scene.textures, 1, 0).expect("thumbnail");
    assert_eq!(thumb.size(), [128, 64]);
    // What a large texture's thumbnail costs on the CPU (once per texture and scene).
    let big = voxen::scene::TextureData::new("big", 1024, 1024, vec![128; 1024 * 1024 * 4]).unwrap();
    let t = std::time::Instant::now();
    let small = voxen::ui::thumbnails::downsample(&big, voxen::ui::thumbnails::MAX_SIDE);
    eprintln!("thumbnail of a 1024x1024 texture: {:?} ({}x{})", t.elapsed(), small.size[0], small.size[1]);
    drop(thumb);
    let tex_count = h.ctx.tex_manager().read().num_allocated();
    // The Materials tool shows each map slot with the same (cached) thumbnail.
    toggle(&mut h, "Textures");
    open(&mut h, "Materials");
    h.get_by_role_and_label(Role::Image, "thumbnail 0: halves");
    h.get_by_label_contains("base_color: texture 0");
    h.get_by_label_contains("normal: texture 1 (loading)");
    assert_eq!(voxen::ui::thumbnails::cached(&h.ctx), (1, 1));
    assert_eq!(h.ctx.tex_manager().read().num_allocated(), tex_count, "a cached thumbnail was uploaded again");
    // A new scene (generation 2) with no textures: the old thumbnail is dropped and freed.
    h.state_mut().scene = Scene::new("b");
    h.state_mut().generation = 2;
    h.run();
    assert_eq!(voxen::ui::thumbnails::cached(&h.ctx), (0, 2));
    h.run();
    assert_eq!(h.ctx.tex_manager().read().num_allocated(), tex_count - 1, "the old thumbnail's egui texture was not freed");
    // The same texture index in another scene gets a new thumbnail.
    h.state_mut().scene = thumbnail_scene("c");
    h.state_mut().generation = 3;
    h.run();
    h.run();
    assert_eq!(voxen::ui::thumbnails::cached(&h.ctx), (1, 3));
}

/// Types `path` into the HDR tool's LUT field and clicks Load LUT.
fn load_lut(h: &mut Harness<'static, State>, path: &std::path::Path) {
    let field = h.get_by_role_and_label(Role::TextInput, "LUT file");
    field.focus();
    h.run();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.key_press(egui::Key::Backspace);
    h.get_by_role_and_label(Role::TextInput, "LUT file").type_text(&path.display().to_string());
    h.run();
    h.get_by_role_and_label(Role::Button, "Load LUT").click_accesskit();
    h.run();
    h.run();
}

#[test]
fn hdr_tool_loads_a_lut_strip_and_shows_a_bad_files_error() {
    use voxen::render::post_assets::{lut_from_fn, lut_to_strip};
    let dir = std::env::temp_dir().join(format!("voxen_test_{}_ui_lut", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("warm.png");
    let lut = lut_from_fn(|[r, g, b]| [(r * 1.2).min(1.0), g, b * 0.8]);
    lut_to_strip(&lut).save(&good).unwrap();
    let bad = dir.join("wrong_size.png");
    image::RgbaImage::new(64, 16).save(&bad).unwrap();
    let mut h = harness();
    open(&mut h, "HDR & Color");
    // Before any load the preview shows the identity strip.
    h.get_by_role_and_label(Role::Image, "LUT strip: identity");
    load_lut(&mut h, &good);
    let sent: Vec<_> = h.state().actions.iter().filter_map(|a| match a { UiAction::LoadLut { path, texels } => Some((path.clone(), texels.clone())), _ => None }).collect();
    assert_eq!(sent, vec![(good.clone(), lut)], "Load LUT did not send the file's LUT");
    assert!(h.state().settings.tonemap.lut, "loading a LUT turns it on");
    let name = format!("LUT strip: {}", good.display());
    h.get_by_role_and_label(Role::Image, &name);
    // A wrong-size strip and a missing file: an error naming the file and why, no action, the
    // preview of the previous LUT kept.
    h.state_mut().actions.clear();
    load_lut(&mut h, &bad);
    h.get_by_label_contains(&format!("{}: LUT image is 64x16, a strip LUT must be 256x16", bad.display()));
    h.get_by_label_contains("(previous LUT kept)");
    assert!(h.state().actions.is_empty(), "a bad LUT was sent: {:?}", h.state().actions);
    h.get_by_role_and_label(Role::Image, &name);
    load_lut(&mut h, &dir.join("missing.png"));
    h.get_by_label_contains("missing.png: file not found");
    assert!(h.state().actions.is_empty());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_split_xray_grip_drags_the_split_on_the_view() {
    use voxen::settings::{DebugChannel, View};
    let mut h = harness();
    // No grip while the split is off, nor with the final view.
    h.state_mut().settings.debug.split_enabled = true;
    h.run();
    assert!(h.query_by_label("xray split handle").is_none(), "a grip on the final view");
    h.state_mut().settings.view = View::Xray(DebugChannel::Albedo);
    h.run();
    let screen = h.ctx.viewport_rect();
    let grip = voxen::ui::split_handle::grip_rect(screen, 0.5).center();
    assert!(h.query_by_label("xray split handle").is_some(), "no grip with the split on");
    let before_status = h.state().status.len();
    h.hover_at(grip);
    h.run();
    h.drag_at(grip);
    h.run();
    for s in 1..=8 {
        h.hover_at(grip + egui::vec2(50.0 * s as f32, 0.0));
        h.run();
    }
    let end = grip + egui::vec2(screen.width() * 0.25, 0.0);
    h.hover_at(end);
    h.run();
    h.drop_at(end);
    h.run();
    let split = h.state().settings.debug.split;
    assert!((split - 0.75).abs() < 0.01, "the split follows the drag: {split}");
    assert_eq!(h.state().status.len(), before_status, "the drag picked in the view: {:?}", h.state().status);
}

/// Selects node `n` as a click in the view would.
fn select(h: &mut Harness<'static, State>, n: usize) {
    for w in &mut h.state_mut().tools.windows {
        w.tool.select_node(Some(n));
    }
    h.run();
}

fn node_by_name(h: &Harness<'static, State>, name: &str) -> usize {
    h.state().scene.nodes.iter().position(|n| n.name == name).expect(name)
}

/// The Scene tool's gizmo mode (radio buttons, keys 1 / 2 / 3): the rotate rings turn the
/// selected node about a world axis through its origin (the grabbed point follows the cursor),
/// the scale handles scale it along a local axis or uniformly; both written into the node's
/// local transform, its other parts kept.
#[test]
fn the_node_gizmo_rotates_and_scales_in_its_modes() {
    use voxen::ui::gizmo::GizmoMode;
    use voxen::ui::{gizmo_rotate, gizmo_scale};
    let mut h = harness();
    let n = node_by_name(&h, "stripe_sphere");
    select(&mut h, n);
    open(&mut h, "Scene");
    h.get_by_role_and_label(Role::RadioButton, "rotate (2)").click_accesskit();
    h.run();
    h.run();
    assert_eq!(h.state().tools.gizmo.mode, GizmoMode::Rotate, "the Scene tool's mode did not reach the gizmo");
    toggle(&mut h, "Scene");
    let screen = h.ctx.viewport_rect();
    let cam = h.state().scene.active_camera().cloned().unwrap();
    let world = |h: &Harness<'static, State>| voxen::scene::pick::node_world(&h.state().scene, n).unwrap();
    let before = world(&h);
    let o = before.w_axis.truncate();
    let local_before = h.state().scene.nodes[n].local;
    // Grab the Y ring (horizontal) at one of its vertices, 45 degrees between +Z and +X, and
    // drag 40 points along its screen tangent.
    let r = voxen::ui::gizmo::handle_length(&cam, o);
    let a = std::f64::consts::FRAC_PI_4;
    let at = |a: f64| voxen::ui::gizmo::project(&cam, screen, o + (glam::DVec3::Z * a.cos() + glam::DVec3::X * a.sin()) * r).unwrap();
    let (grab, next) = (at(a), at(a + 0.05));
    let dir = (next - grab).normalized();
    drag_along(&mut h, grab, dir, 40.0);
    assert_eq!(h.state().tools.selected_node(), Some(n), "the ring drag re-picked");
    let turned = gizmo_rotate::angle_about(
        glam::DVec3::Y,
        gizmo_rotate::ring_vector(&cam, screen, o, 1, grab).unwrap(),
        gizmo_rotate::ring_vector(&cam, screen, o, 1, grab + dir * 40.0).unwrap(),
    );
    assert!(turned.abs() > 0.1, "the drag turned only {turned} rad");
    let after = world(&h);
    let (s0, q0, t0) = before.to_scale_rotation_translation();
    let (s1, q1, t1) = after.to_scale_rotation_translation();
    assert!((t1 - t0).length() < 1e-9, "the origin moved: {t0} -> {t1}");
    assert!((s1 - s0).length() < 1e-9, "the scale changed: {s0} -> {s1}");
    let want = glam::DQuat::from_rotation_y(turned) * q0;
    assert!(q1.angle_between(want) < 1e-6, "rotation {q1} want {want}");
    assert_ne!(h.state().scene.nodes[n].local, local_before);
    // Key 3: scale mode. Drag the X handle's tip outwards by its own screen length.
    h.key_press(egui::Key::Num3);
    h.run();
    h.run();
    assert_eq!(h.state().tools.gizmo.mode, GizmoMode::Scale, "key 3 did not switch to scale");
    let w = world(&h);
    let axes = [w.x_axis, w.y_axis, w.z_axis].map(|a| a.truncate().normalize());
    let handles = gizmo_scale::handles_at(&cam, screen, o, axes);
    let &(_, a0, b0) = handles.iter().find(|(k, _, _)| *k == 0).expect("an X handle on screen");
    let (dir, len) = ((b0 - a0).normalized(), (b0 - a0).length());
    let scale_before = h.state().scene.nodes[n].local.to_scale_rotation_translation().0;
    drag_along(&mut h, b0, dir, len);
    let t = |p: egui::Pos2| {
        let (ro, rd) = voxen::ui::gizmo::screen_ray(&cam, screen, p).unwrap();
        voxen::ui::gizmo::closest_on_axis(o, axes[0], ro, rd).unwrap()
    };
    let factor = gizmo_scale::axis_factor(t(b0), t(b0 + dir * len));
    assert!(factor > 1.5, "factor {factor}");
    let scale = h.state().scene.nodes[n].local.to_scale_rotation_translation().0;
    assert!((scale.x - scale_before.x * factor).abs() < 1e-6 && (scale.y - scale_before.y).abs() < 1e-9 && (scale.z - scale_before.z).abs() < 1e-9, "{scale_before} -> {scale} (factor {factor})");
    // The uniform square at the centre: 50 points right is x1.5 on every axis.
    let c = voxen::ui::gizmo::project(&cam, screen, o).unwrap();
    drag_along(&mut h, c, egui::vec2(1.0, 0.0), 50.0);
    let s2 = h.state().scene.nodes[n].local.to_scale_rotation_translation().0;
    assert!((s2 - scale * 1.5).length() < 1e-6, "{scale} -> {s2}");
    // Key 4: scale along the world axes. The node is turned about Y (the ring drag), so world X
    // is not one of its axes: the X handle's drag scales the x of every world axis.
    h.key_press(egui::Key::Num4);
    h.run();
    h.run();
    assert_eq!(h.state().tools.gizmo.mode, GizmoMode::ScaleWorld, "key 4 did not switch to world-axis scale");
    let w0 = world(&h);
    let world_axes = [glam::DVec3::X, glam::DVec3::Y, glam::DVec3::Z];
    let handles = gizmo_scale::handles_at(&cam, screen, o, world_axes);
    let &(_, a0, b0) = handles.iter().find(|(k, _, _)| *k == 0).expect("a world X handle on screen");
    let (dir, len) = ((b0 - a0).normalized(), (b0 - a0).length());
    drag_along(&mut h, b0, dir, len);
    let tw = |p: egui::Pos2| {
        let (ro, rd) = voxen::ui::gizmo::screen_ray(&cam, screen, p).unwrap();
        voxen::ui::gizmo::closest_on_axis(o, glam::DVec3::X, ro, rd).unwrap()
    };
    let fx = gizmo_scale::axis_factor(tw(b0), tw(b0 + dir * len));
    assert!(fx > 1.5, "factor {fx}");
    let w1 = world(&h);
    for k in 0..3 {
        let (a, b) = (w0.col(k).truncate(), w1.col(k).truncate());
        assert!((b - glam::DVec3::new(a.x * fx, a.y, a.z)).length() < 1e-6, "world axis {k}: {a} -> {b} (factor {fx})");
    }
    assert!((w1.w_axis - w0.w_axis).length() < 1e-9, "the origin moved");
    // Key 1: back to translate.
    h.key_press(egui::Key::Num1);
    h.run();
    h.run();
    assert_eq!(h.state().tools.gizmo.mode, GizmoMode::Translate);
}

/// A directional light's gizmo is its rotation rings at the head of its arrow (the scene's
/// centre): a drag on the X ring turns its direction about world X.
#[test]
fn the_light_gizmo_turns_a_directional_lights_direction() {
    use voxen::ui::gizmo_rotate;
    let mut h = harness();
    open(&mut h, "Lights");
    h.get_by_role_and_label(Role::Button, "New Directional").click_accesskit();
    h.run();
    h.run();
    let i = h.state().scene.lights.len() - 1;
    let dir = |h: &Harness<'static, State>| match h.state().scene.lights[i].kind {
        LightKind::Directional { direction } => direction,
        _ => unreachable!(),
    };
    let d0 = dir(&h);
    let cam = h.state().scene.active_camera().cloned().unwrap();
    let screen = h.ctx.viewport_rect();
    let o = h.state().scene.bounds().center();
    let r = voxen::ui::gizmo::handle_length(&cam, o);
    // The X ring (in the YZ plane) at its vertex 45 degrees between +Y and +Z.
    let at = |a: f64| voxen::ui::gizmo::project(&cam, screen, o + (glam::DVec3::Y * a.cos() + glam::DVec3::Z * a.sin()) * r).unwrap();
    let a = std::f64::consts::FRAC_PI_4;
    let (grab, next) = (at(a), at(a + 0.05));
    let step = (next - grab).normalized();
    drag_along(&mut h, grab, step, 30.0);
    let turned = gizmo_rotate::angle_about(
        glam::DVec3::X,
        gizmo_rotate::ring_vector(&cam, screen, o, 0, grab).unwrap(),
        gizmo_rotate::ring_vector(&cam, screen, o, 0, grab + step * 30.0).unwrap(),
    );
    assert!(turned.abs() > 0.05, "turned {turned}");
    let d1 = dir(&h);
    let want = gizmo_rotate::rotate_direction(d0, glam::DVec3::X, turned);
    assert!((d1 - want).length() < 1e-5, "{d0} -> {d1}, want {want}");
    assert!((d1.x - d0.x).abs() < 1e-6 && (d1.length() - 1.0).abs() < 1e-5);
    assert_eq!(h.state().tools.selected_node(), None, "the ring drag was a pick");
    // A spot light: arrows in translate mode, rings (its direction) in rotate mode (key 2).
    h.get_by_role_and_label(Role::Button, "New Spot").click_accesskit();
    h.run();
    h.run();
    let red = voxen::ui::gizmo::AXES[0].1;
    assert!(lines_of(&h, red).len() < voxen::ui::gizmo_rotate::SEGMENTS, "rings on a spot light in translate mode");
    h.key_press(egui::Key::Num2);
    h.run();
    h.run();
    assert_eq!(lines_of(&h, red).len(), voxen::ui::gizmo_rotate::SEGMENTS, "no X ring on the spot light in rotate mode");
}

fn lines_of(h: &Harness<'static, State>, color: egui::Color32) -> Vec<[egui::Pos2; 2]> {
    h.output()
        .shapes
        .iter()
        .filter_map(|s| match &s.shape {
            egui::Shape::LineSegment { points, stroke } if stroke.color == color => Some(*points),
            _ => None,
        })
        .collect()
}

/// "show voxelizer volume" outlines the renderer's voxelizer grid (or, before there is one,
/// the grid planned from the settings); "main camera frustum" outlines the main camera's
/// frustum only while the view uses another camera.
#[test]
fn helpers_outline_the_voxelizer_volume_and_the_main_camera_frustum() {
    use voxen::ui::helpers::{grid_box, main_frustum_on_screen, FRUSTUM_COLOR, VOXELIZER_COLOR};
    let mut h = harness();
    open(&mut h, "Voxelizer");
    assert!(lines_of(&h, VOXELIZER_COLOR).is_empty());
    h.get_by_role_and_label(Role::CheckBox, "show voxelizer volume").click_accesskit();
    h.run();
    assert!(h.state().settings.helpers.voxelizer_volume);
    toggle(&mut h, "Voxelizer");
    let screen = h.ctx.viewport_rect();
    let cam = h.state().scene.active_camera().cloned().unwrap();
    // The renderer's grid.
    let grid = voxen::voxel::voxelize::GridMapping { origin: [-1.0, 0.0, -1.0], voxel_size: [0.25; 3], dims: [8, 4, 8] };
    h.state_mut().grid = Some(grid);
    h.run();
    let expected = voxen::ui::viewport::box_outline(&cam, screen, &grid_box(&grid));
    assert_eq!(expected.len(), 12);
    assert_eq!(lines_of(&h, VOXELIZER_COLOR), expected);
    // None yet: the grid fitted to the demo's meshes (floor 20 x 20), then the cube in front of
    // the main camera.
    h.state_mut().grid = None;
    h.run();
    let t = std::time::Instant::now();
    let planned = voxen::render::gpu_voxels::planned_mapping(&h.state().scene, &h.state().settings.gpu_voxels).unwrap();
    eprintln!("planned voxelizer grid of the demo (fitted, CPU): {:?} -> {:?}", t.elapsed(), planned.dims);
    let b = grid_box(&planned);
    assert!((b.max.x - b.min.x - 20.0).abs() < 0.2, "{b:?}");
    assert_eq!(lines_of(&h, VOXELIZER_COLOR), voxen::ui::viewport::box_outline(&cam, screen, &b));
    h.state_mut().settings.gpu_voxels.placement = voxen::settings::VoxelizerPlacement::InFrontOfCamera;
    h.run();
    let (min, side) = h.state().settings.gpu_voxels.camera_box(h.state().scene.main_camera().unwrap()).unwrap();
    let cube = grid_box(&voxen::voxel::voxelize::GridMapping::cube(min, side, 128));
    assert_eq!(lines_of(&h, VOXELIZER_COLOR), voxen::ui::viewport::box_outline(&cam, screen, &cube));
    // The main camera's frustum: nothing while it is the camera in use.
    open(&mut h, "Rendering");
    h.get_by_role_and_label(Role::CheckBox, "main camera frustum (when using another camera)").click_accesskit();
    h.run();
    assert!(h.state().settings.helpers.main_camera_frustum);
    toggle(&mut h, "Rendering");
    assert!(lines_of(&h, FRUSTUM_COLOR).is_empty(), "a frustum drawn through the main camera itself");
    let above = voxen::scene::Camera::look_at("above", glam::DVec3::new(0.0, 60.0, 0.01), glam::DVec3::ZERO, 60f32.to_radians());
    h.state_mut().scene.cameras.push(above.clone());
    h.state_mut().scene.active_camera = h.state().scene.cameras.len() - 1;
    h.run();
    let lines = lines_of(&h, FRUSTUM_COLOR);
    assert_eq!(lines.len(), 12);
    assert_eq!(Some(lines.clone()), main_frustum_on_screen(&h.state().scene, &above, screen));
    // The near rectangle is (almost) a point where the main camera is.
    let eye = voxen::ui::gizmo::project(&above, screen, h.state().scene.main_camera().unwrap().position).unwrap();
    assert!((lines[0][0] - eye).length() < 5.0 && (lines[1][0] - eye).length() > 50.0, "{:?} vs the eye at {eye:?}", lines[0]);
    // Off: nothing.
    h.state_mut().settings.helpers = Default::default();
    h.run();
    assert!(lines_of(&h, FRUSTUM_COLOR).is_empty() && lines_of(&h, VOXELIZER_COLOR).is_empty());
}

/// The Scene tool shows the renderer's culling count of the last frame.
#[test]
fn scene_tool_shows_frustum_culling_stats() {
    let mut h = harness();
    h.state_mut().instances = 9;
    h.state_mut().visible = 6;
    open(&mut h, "Scene");
    h.get_by_label("instances: 9 total, 6 drawn, 3 culled (main camera frustum)");
    h.state_mut().visible = 9;
    h.run();
    h.get_by_label("instances: 9 total, 9 drawn, 0 culled (main camera frustum)");
}

/// Xray "animate": the split sweeps with the frame time (here set through egui's input time).
#[test]
fn xray_animate_sweeps_the_split_with_time() {
    let mut h = harness();
    open(&mut h, "Xray");
    assert!(h.query_by_role_and_label(Role::CheckBox, "animate (sweep the split)").is_none(), "animate without the split screen");
    h.get_by_role_and_label(Role::CheckBox, "split screen (final | channel)").click_accesskit();
    h.run();
    // While animating the UI keeps repainting: single frames (`step`), not `run`.
    h.get_by_role_and_label(Role::CheckBox, "animate (sweep the split)").click_accesskit();
    h.step();
    h.step();
    assert!(h.state().settings.debug.animate);
    let period = h.state().settings.debug.animate_period_s as f64;
    for (t, want) in [(0.25, 0.5), (0.5, 1.0), (0.75, 0.5), (1.0, 0.0)] {
        h.input_mut().time = Some(t * period);
        h.step();
        let split = h.state().settings.debug.split;
        assert!((split - want).abs() < 1e-4, "at {t} periods the split is {split}, want {want}");
    }
    // Off: the split stays where it was.
    h.get_by_role_and_label(Role::CheckBox, "animate (sweep the split)").click_accesskit();
    h.step();
    h.step();
    h.input_mut().time = Some(0.5 * period);
    h.run();
    assert!(h.state().settings.debug.split.abs() < 1e-4);
}

/// Delete is enabled only for a texture no material uses; it removes it from the scene,
/// renumbers the later textures' maps and tells the viewer.
#[test]
fn textures_delete_only_unused_ones() {
    let mut h = harness();
    let mut s = thumbnail_scene("del");
    // 0: used (base colour), 1: streaming in (normal map), 2: unused, 3: used by the emissive map.
    let t = |name: &str| Some(voxen::scene::TextureData::new(name, 2, 2, vec![200; 16]).unwrap());
    s.textures[1] = t("normals");
    s.textures.push(t("unused"));
    s.textures.push(t("glow"));
    s.materials[0].maps.emissive = Some(voxen::scene::TextureRef::new(3, true));
    h.state_mut().scene = s;
    h.state_mut().generation = 7;
    open(&mut h, "Textures");
    use egui_kittest::kittest::NodeT;
    let enabled = |h: &Harness<'static, State>, i: usize| !h.get_by_role_and_label(Role::Button, &format!("Delete {i}")).accesskit_node().is_disabled();
    assert_eq!((0..4).map(|i| enabled(&h, i)).collect::<Vec<_>>(), [false, false, true, false], "only the unused texture can be deleted");
    h.get_by_role_and_label(Role::Button, "Delete 2").click_accesskit();
    h.run();
    let sc = &h.state().scene;
    assert_eq!(sc.textures.len(), 3);
    assert_eq!(sc.textures[2].as_ref().unwrap().name, "glow");
    assert_eq!(sc.materials[0].maps.emissive.map(|r| r.texture), Some(2), "the emissive map was not renumbered");
    assert!(h.state().actions.contains(&UiAction::TextureRemoved(2)), "{:?}", h.state().actions);
    h.get_by_role_and_label(Role::Image, "thumbnail 2: glow");
    // A disabled Delete does nothing when clicked.
    h.get_by_role_and_label(Role::Button, "Delete 0").click_accesskit();
    h.run();
    assert_eq!(h.state().scene.textures.len(), 3);
    // While a texture streams in, nothing can be deleted.
    h.state_mut().scene.textures.push(None);
    h.state_mut().scene.textures.push(t("late"));
    h.run();
    assert!(!enabled(&h, 4), "a delete while textures stream in");
}

/// Export voxels writes the scene voxelized on the voxelizer's grid to .vox (read back by the
/// project's loader), and a path that cannot be written gives an error naming it.
#[test]
fn voxelizer_exports_the_scenes_voxels() {
    let dir = std::env::temp_dir().join(format!("voxen_test_{}_ui_vox_export", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut h = harness();
    h.state_mut().settings.gpu_voxels.resolution = 48;
    open(&mut h, "Voxelizer");
    let set_path = |h: &mut Harness<'static, State>, p: &str| {
        h.get_by_role_and_label(Role::TextInput, "export to").focus();
        h.run();
        h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
        h.key_press(egui::Key::Backspace);
        h.get_by_role_and_label(Role::TextInput, "export to").type_text(p);
        h.run();
    };
    let out = dir.join("scene.vox");
    set_path(&mut h, out.to_str().unwrap());
    h.get_by_role_and_label(Role::Button, "Export voxels").click_accesskit();
    h.run();
    let last = h.state().status.last().cloned().unwrap_or_default();
    assert!(last.starts_with("exported ") && last.contains("scene.vox"), "{last}");
    eprintln!("{last}");
    let planned = voxen::render::gpu_voxels::planned_mapping(&h.state().scene, &h.state().settings.gpu_voxels).unwrap();
    let want = voxen::voxel::storage::VoxelRead::count(&voxen::voxel::scene_export::voxelize_scene(&h.state().scene, &planned).unwrap().voxels);
    let (back, _) = voxen::voxel::io::vox::load_vox_volume(&out, 4096, 1 << 26).expect("the export loads");
    assert_eq!(voxen::voxel::storage::VoxelRead::count(&back), want);
    assert!(last.contains(&format!("exported {want} voxels")), "{last}");
    // Into a folder that does not exist: the error names the file.
    let bad = dir.join("missing/scene.vox");
    set_path(&mut h, bad.to_str().unwrap());
    h.get_by_role_and_label(Role::Button, "Export voxels").click_accesskit();
    h.run();
    let last = h.state().status.last().cloned().unwrap_or_default();
    assert!(last.starts_with("export failed: ") && last.contains(&bad.display().to_string()), "{last}");
    h.get_by_label(&last);
    std::fs::remove_dir_all(&dir).ok();
}

/// The Voxel edit tool: mode, shape and size change the brush through the UI (ranges and labels
/// from `voxel::edit`); Undo / Redo / Save / Load ask the viewer; with the tool open a click on
/// the view is a brush stroke at the click's NDC (and not a node pick); over a window it is
/// neither; without a world to edit the view keeps picking nodes.
#[test]
fn voxel_edit_tool_changes_the_brush_and_clicks_on_the_view_edit() {
    use voxen::voxel::edit::{BrushMode, BrushShape, SIZE_LABEL};
    let mut h = harness();
    h.state_mut().voxel_edit.world = Some("a test world".into());
    open(&mut h, "Voxel edit");
    assert!(h.query_by_label("editing a test world").is_some());
    let before = h.state().voxel_edit.brush;
    assert_eq!((before.shape, before.mode), (BrushShape::Sphere, BrushMode::Add));
    h.get_by_role_and_label(Role::RadioButton, "box").click_accesskit();
    h.run();
    h.get_by_role_and_label(Role::RadioButton, "paint").click_accesskit();
    h.run();
    slider_up(&mut h, SIZE_LABEL);
    slider_up(&mut h, SIZE_LABEL);
    let b = h.state().voxel_edit.brush;
    assert_eq!((b.shape, b.mode, b.size), (BrushShape::Box, BrushMode::Paint, before.size + 2));
    // Undo / Redo are enabled by the viewer's counts.
    h.get_by_role_and_label(Role::Button, "Undo").click_accesskit();
    h.run();
    assert!(h.state().actions.is_empty(), "Undo is disabled without edits");
    h.state_mut().voxel_edit.edits = 3;
    h.run();
    assert!(h.query_by_label("3 edits, 0 to redo").is_some());
    h.get_by_role_and_label(Role::Button, "Undo").click_accesskit();
    h.run();
    assert_eq!(h.state_mut().actions.drain(..).collect::<Vec<_>>(), vec![UiAction::UndoVoxelEdit]);
    // Save and Load use the path field.
    h.get_by_role_and_label(Role::Button, "Save .vox...").click_accesskit();
    h.run();
    h.get_by_role_and_label(Role::Button, "Load .vox").click_accesskit();
    h.run();
    let p = std::path::PathBuf::from(&h.state().voxel_edit.path);
    assert_eq!(h.state_mut().actions.drain(..).collect::<Vec<_>>(), vec![UiAction::SaveVox(p.clone()), UiAction::LoadVox(p)]);
    // A click on the view (away from the tool window, lower right) is a stroke at its NDC.
    let screen = h.ctx.viewport_rect();
    let at = egui::pos2(screen.width() * 0.8, screen.height() * 0.75);
    click(&mut h, at);
    let actions: Vec<UiAction> = h.state_mut().actions.drain(..).collect();
    let n = voxen::ui::viewport::ndc(screen, at);
    assert_eq!(actions, vec![UiAction::EditVoxels { ndc: [n.x, n.y], drag: false }]);
    assert!(!h.state().status.iter().any(|s| s.starts_with("picked")), "a stroke is not a node pick: {:?}", h.state().status);
    // A drag on the view: the press starts the stroke, each move with the button held goes on
    // (the viewer joins them into one undo entry).
    drag_along(&mut h, at, egui::vec2(-1.0, 0.0), 40.0);
    let actions: Vec<UiAction> = h.state_mut().actions.drain(..).collect();
    assert_eq!(actions.first(), Some(&UiAction::EditVoxels { ndc: [n.x, n.y], drag: false }), "{actions:?}");
    assert!(actions.len() >= 4 && actions[1..].iter().all(|a| matches!(a, UiAction::EditVoxels { drag: true, .. })), "{actions:?}");
    let end = voxen::ui::viewport::ndc(screen, at - egui::vec2(30.0, 0.0));
    assert!(actions.iter().any(|a| *a == UiAction::EditVoxels { ndc: [end.x, end.y], drag: true }), "{actions:?}");
    // Moving without the button is no stroke, but the pointer is where the preview is picked.
    h.hover_at(at);
    h.run();
    assert!(h.state().actions.is_empty());
    assert_eq!(h.state().voxel_edit.hover, Some([n.x, n.y]));
    // The brush preview the viewer picked for it is drawn over the view: its segments.
    let lines = |h: &Harness<'static, State>| h.output().shapes.iter().filter(|c| matches!(c.shape, egui::Shape::LineSegment { .. })).count();
    h.run();
    let without = lines(&h);
    let cam = h.state().scene.active_camera().cloned().expect("camera");
    let c = cam.position + cam.forward().as_dvec3() * 4.0;
    let pick = voxen::voxel::edit::VoxelPick { voxel: [0, 0, 0], normal: [0, 0, 1] };
    let outline: Vec<[glam::DVec3; 2]> = voxen::voxel::edit::brush_outline(&Default::default(), &pick, 0.1).into_iter().map(|[a, b]| [a + c, b + c]).collect();
    h.state_mut().voxel_edit.preview = outline.clone();
    h.run();
    assert_eq!(lines(&h), without + outline.len(), "every segment of the preview is drawn");
    // A click on the tool's window is neither.
    let label = h.get_by_label("editing a test world").rect().center();
    click(&mut h, label);
    assert!(h.state().actions.is_empty(), "{:?}", h.state().actions);
    // Without a world to edit, clicks on the view pick nodes again.
    h.state_mut().voxel_edit.world = None;
    h.run();
    click(&mut h, at);
    assert!(h.state().actions.is_empty());
    assert!(h.state().status.iter().any(|s| s.starts_with("picked")), "{:?}", h.state().status);
}

//! Cameras: the list (M: main camera, used for culling and shadows; *: camera in use), New,
//! Copy, Delete, Use, Set Main, and every field of the camera in use (position, yaw / pitch,
//! perspective fov + near or orthographic size + near / far, speed; up / front / right shown).
#![deny(unsafe_code)]
use super::{Tool, ToolModel};
use crate::scene::{Camera, Projection, Scene};
use crate::ui::widgets::vec3;

pub struct Cameras;

/// What a row's button asked for.
enum Op {
    Use(usize),
    Main(usize),
    Delete(usize),
}

/// Deletes camera `i` (never the last one), keeping the main and in-use indices on the same
/// cameras (or on camera 0 when theirs was deleted).
pub fn delete_camera(scene: &mut Scene, i: usize) {
    if scene.cameras.len() <= 1 || i >= scene.cameras.len() {
        return;
    }
    scene.cameras.remove(i);
    let fix = |k: usize| if k == i { 0 } else if k > i { k - 1 } else { k };
    scene.main_camera = fix(scene.main_camera);
    scene.active_camera = fix(scene.active_camera);
}

impl Tool for Cameras {
    fn name(&self) -> &'static str {
        "Cameras"
    }

    fn ui(&mut self, ui: &mut egui::Ui, m: &mut ToolModel) {
        let scene = &mut *m.scene;
        let (main, active) = (scene.main_camera, scene.active_camera);
        let mut op = None;
        for (i, c) in scene.cameras.iter().enumerate() {
            ui.horizontal(|ui| {
                ui.monospace(format!("{}{} {}", if i == main { "M" } else { " " }, if i == active { "*" } else { " " }, c.name));
                if ui.small_button(format!("Use {i}")).clicked() {
                    op = Some(Op::Use(i));
                }
                if ui.small_button(format!("Set Main {i}")).clicked() {
                    op = Some(Op::Main(i));
                }
                if ui.add_enabled(scene.cameras.len() > 1, egui::Button::new(format!("Delete {i}")).small()).clicked() {
                    op = Some(Op::Delete(i));
                }
            });
        }
        match op {
            Some(Op::Use(i)) => scene.active_camera = i,
            Some(Op::Main(i)) => scene.main_camera = i,
            Some(Op::Delete(i)) => delete_camera(scene, i),
            None => {}
        }
        ui.horizontal(|ui| {
            if ui.button("New camera").clicked() {
                let base = scene.active_camera().cloned().unwrap_or_default();
                scene.cameras.push(Camera { name: format!("camera {}", scene.cameras.len()), projection: Projection::default(), ..base });
                scene.active_camera = scene.cameras.len() - 1;
            }
            if ui.button("Copy camera in use").clicked() {
                if let Some(mut c) = scene.active_camera().cloned() {
                    c.name = format!("{} copy", c.name);
                    scene.cameras.push(c);
                }
            }
        });
        ui.separator();
        let Some(c) = scene.active_camera_mut() else { return };
        ui.horizontal(|ui| {
            ui.label("name");
            ui.text_edit_singleline(&mut c.name);
        });
        let mut p = c.position.to_array();
        if vec3(ui, "position", &mut p, 0.05) {
            c.position = glam::DVec3::from_array(p);
        }
        let mut yaw = c.yaw.to_degrees();
        if ui.add(egui::Slider::new(&mut yaw, -180.0..=180.0).text("yaw (deg)")).changed() {
            c.yaw = yaw.to_radians();
        }
        let mut pitch = c.pitch.to_degrees();
        if ui.add(egui::Slider::new(&mut pitch, -89.9..=89.9).text("pitch (deg)")).changed() {
            c.set_pitch(pitch.to_radians());
        }
        let mut ortho = matches!(c.projection, Projection::Orthographic { .. });
        ui.horizontal(|ui| {
            ui.radio_value(&mut ortho, false, "perspective");
            ui.radio_value(&mut ortho, true, "orthographic");
        });
        c.projection = match (ortho, c.projection) {
            (false, Projection::Orthographic { near, .. }) => Projection::Perspective { fov_y: 60f32.to_radians(), near },
            (true, Projection::Perspective { near, .. }) => Projection::Orthographic { half_height: 10.0, near, far: 1000.0 },
            (_, p) => p,
        };
        match &mut c.projection {
            Projection::Perspective { fov_y, near } => {
                let mut fov = fov_y.to_degrees();
                if ui.add(egui::Slider::new(&mut fov, 5.0..=170.0).text("fov (deg)")).changed() {
                    *fov_y = fov.to_radians();
                }
                ui.add(egui::Slider::new(near, 0.001..=10.0).logarithmic(true).text("near"));
                ui.small("far: infinite (reverse-Z)");
            }
            Projection::Orthographic { half_height, near, far } => {
                ui.add(egui::Slider::new(half_height, 0.01..=1000.0).logarithmic(true).text("ortho half height"));
                ui.add(egui::Slider::new(near, -1000.0..=1000.0).text("near"));
                ui.add(egui::Slider::new(far, 0.01..=100000.0).logarithmic(true).text("far"));
                *far = far.max(*near + 1e-3);
            }
        }
        ui.add(egui::Slider::new(&mut c.speed, 0.1..=200.0).logarithmic(true).text("speed"));
        let (f, r, u) = (c.forward(), c.right(), c.up());
        ui.small(format!("front {:.2} {:.2} {:.2}  right {:.2} {:.2} {:.2}  up {:.2} {:.2} {:.2}", f.x, f.y, f.z, r.x, r.y, r.z, u.x, u.y, u.z));
    }
}

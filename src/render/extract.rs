//! Extract: from the CPU scene to this frame's GPU data. Culls with the *main* camera, places
//! everything relative to the camera *in use* (f64 subtraction, then f32).
#![deny(unsafe_code)]
use super::shadow_setup::{shadow_frame_with, ShadowFrame};
use crate::gpu_types::*;
use crate::scene::{Camera, LightKind, Scene};
use crate::settings::{RenderSettings, Shading, View};
use glam::{DMat3, DMat4, Mat4};

/// One draw of the G-buffer pass.
#[derive(Clone, Copy, Debug)]
pub struct Draw {
    pub mesh: usize,
    pub instance: u32,
    pub material: u32,
    pub double_sided: bool,
    pub wireframe: bool,
}

pub struct FrameData {
    pub constants: FrameConstants,
    pub lights: Vec<GpuLight>,
    pub instances: Vec<GpuInstance>,
    /// Per entry of `instances`: its (node, mesh) and world matrix (`render::motion` keeps
    /// them for the next frame's `prev_model`).
    pub instance_worlds: Vec<((usize, usize), DMat4)>,
    pub draws: Vec<Draw>,
    /// Instances before culling.
    pub total_instances: usize,
    /// The main light's shadow map setup, when shadows are on and a light casts them.
    pub shadow: Option<ShadowFrame>,
    pub ssao: SsaoConstants,
    /// TAA: the unjittered camera-relative view-projection and this frame's jitter (uv units;
    /// zero unless TAA is on, when `constants.view_proj` holds the jittered one).
    pub unjittered_view_proj: Mat4,
    pub jitter_uv: glam::Vec2,
}

fn cols(m: Mat4) -> [[f32; 4]; 4] {
    m.to_cols_array_2d()
}

/// A fallback camera when a scene has none.
pub fn camera_of(scene: &Scene) -> Camera {
    scene.active_camera().cloned().unwrap_or_else(|| Camera::look_at("default", glam::DVec3::new(0.0, 1.0, 5.0), glam::DVec3::ZERO, 60f32.to_radians()))
}

pub fn extract(scene: &Scene, width: u32, height: u32, settings: &RenderSettings, frame_index: u64, time: f32) -> FrameData {
    let aspect = width.max(1) as f32 / height.max(1) as f32;
    let cam = camera_of(scene);
    let unjittered_view_proj = cam.view_proj_relative(aspect);
    // TAA: a Halton(2,3) sub-pixel offset of the projection, a translation in clip space.
    let (jx, jy) = if settings.taa.enabled { crate::settings::taa::jitter(frame_index, settings.taa.jitter_samples) } else { (0.0, 0.0) };
    let j_ndc = glam::Vec2::new(2.0 * jx / width.max(1) as f32, 2.0 * jy / height.max(1) as f32);
    let view_proj = if settings.taa.enabled { Mat4::from_translation(j_ndc.extend(0.0)) * unjittered_view_proj } else { unjittered_view_proj };
    let eye = cam.position;
    let total_instances = scene.instances().len();
    let visible = scene.visible_instances(aspect);
    let mut instances = Vec::with_capacity(visible.len());
    let mut draws = Vec::with_capacity(visible.len());
    let mut instance_worlds = Vec::with_capacity(visible.len());
    for inst in &visible {
        let Some(mesh) = scene.meshes.get(inst.mesh) else { continue };
        let rel = DMat4::from_translation(-eye) * inst.world;
        let n3 = DMat3::from_mat4(inst.world).inverse().transpose();
        let normal = if n3.is_finite() { DMat4::from_mat3(n3) } else { DMat4::IDENTITY };
        let model = cols(rel.as_mat4());
        instances.push(GpuInstance { model, normal: cols(normal.as_mat4()), prev_model: model });
        instance_worlds.push(((inst.node, inst.mesh), inst.world));
        let material = mesh.material.min(scene.materials.len().saturating_sub(1));
        let m = scene.materials.get(material);
        draws.push(Draw {
            mesh: inst.mesh,
            instance: instances.len() as u32 - 1,
            material: material as u32,
            double_sided: m.map(|m| m.double_sided).unwrap_or(false),
            wireframe: settings.gbuffer.force_wireframe || m.map(|m| m.wireframe).unwrap_or(false),
        });
    }
    let mut lights = Vec::new();
    for l in scene.lights.iter().filter(|l| l.enabled) {
        let pos = l.world_position(eye).map(|p| (p - eye).as_vec3()).unwrap_or_default();
        let (kind, dir, cones) = match l.kind {
            LightKind::Directional { direction } => (LIGHT_DIRECTIONAL, direction, [1.0, 1.0]),
            LightKind::Point { .. } => (LIGHT_POINT, glam::Vec3::NEG_Y, [1.0, 1.0]),
            LightKind::Spot { direction, inner_cone, outer_cone, .. } => (LIGHT_SPOT, direction, [inner_cone.cos(), outer_cone.cos()]),
        };
        let dir = dir.try_normalize().unwrap_or(glam::Vec3::NEG_Y);
        lights.push(GpuLight {
            position: [pos.x, pos.y, pos.z, kind as f32],
            direction: [dir.x, dir.y, dir.z, l.intensity],
            // w: range (-1 unbounded), see passes::light_cull::light_range.
            ambient: l.ambient.extend(super::passes::light_cull::light_range(l, settings.light_culling.cutoff).unwrap_or(-1.0)).into(),
            diffuse: l.diffuse.extend(0.0).into(),
            specular: l.specular.extend(0.0).into(),
            attenuation: [l.linear, l.quadratic, cones[0], cones[1]],
        });
    }
    let shading = if !settings.lighting.enabled {
        2
    } else {
        match settings.lighting.shading {
            Shading::BlinnPhong => 0,
            Shading::Phong => 1,
            Shading::Pbr => 3,
        }
    };
    let debug = match settings.view {
        View::Final => u32::MAX,
        View::Xray(c) => c as u32,
    };
    let bg = settings.lighting.background;
    let constants = FrameConstants {
        view_proj: cols(view_proj),
        inv_view_proj: cols(view_proj.inverse()),
        view: cols(cam.view_rotation()),
        viewport: [width as f32, height as f32, 1.0 / width.max(1) as f32, 1.0 / height.max(1) as f32],
        ambient: scene.ambient.extend(0.0).into(),
        background: [bg[0], bg[1], bg[2], 0.0],
        camera: [cam.near(), settings.tonemap.exposure, settings.tonemap.gamma, time],
        counts: [lights.len() as u32, shading, debug, frame_index as u32],
        fog: {
            let a = &settings.atmosphere;
            let d = if a.fog { a.fog_density.max(0.0) } else { 0.0 };
            [a.fog_color[0], a.fog_color[1], a.fog_color[2], d]
        },
        fog_rim: {
            let a = &settings.atmosphere;
            [a.fog_exponent.max(0.01), if a.rim { a.rim_multiplier.max(0.0) } else { 0.0 }, a.rim_start, a.rim_end.max(a.rim_start + 1e-3)]
        },
    };
    // Cascades follow the main camera (the culling camera), as everything view-dependent.
    let main = scene.main_camera().cloned().unwrap_or_else(|| cam.clone());
    let cascades = Some((&main, aspect, &settings.cascades));
    let shadow = if settings.shadow.enabled { shadow_frame_with(scene, &settings.shadow, cascades, eye) } else { None };
    let ssao = super::passes::ssao::constants(&settings.ssao);
    FrameData { constants, lights, instances, instance_worlds, draws, total_instances, shadow, ssao, unjittered_view_proj, jitter_uv: j_ndc * 0.5 }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{primitives, Material, Model, Node};
    use glam::{DAffine3, DVec3};

    /// The main camera looks down -Z from the origin: the box at z = -10 is drawn, the one at
    /// z = +10 (behind it) is culled, and both count in the total.
    #[test]
    fn an_instance_behind_the_main_camera_is_culled() {
        let mut s = Scene::new("cull");
        s.meshes.push(primitives::cube(1.0));
        s.materials.push(Material::default());
        for (name, z) in [("front", -10.0), ("behind", 10.0)] {
            s.nodes.push(Node::new(name, DAffine3::from_translation(DVec3::new(0.0, 0.0, z))).with_meshes(vec![0]));
        }
        s.models.push(Model::new("m", vec![0, 1]));
        s.cameras.push(Camera::look_at("main", DVec3::ZERO, DVec3::new(0.0, 0.0, -1.0), 60f32.to_radians()));
        let data = extract(&s, 64, 64, &RenderSettings::default(), 0, 0.0);
        assert_eq!((data.total_instances, data.instances.len(), data.draws.len()), (2, 1, 1));
        let drawn = glam::Mat4::from_cols_array_2d(&data.instances[0].model).w_axis;
        assert_eq!(drawn.z, -10.0, "the front box is the one drawn");
        // Turned round, the camera draws the other one.
        s.cameras[0] = Camera::look_at("main", DVec3::ZERO, DVec3::new(0.0, 0.0, 1.0), 60f32.to_radians());
        let data = extract(&s, 64, 64, &RenderSettings::default(), 0, 0.0);
        assert_eq!(data.instances.len(), 1);
        assert_eq!(glam::Mat4::from_cols_array_2d(&data.instances[0].model).w_axis.z, 10.0);
    }
}

//! Where a volume is: the GPU ray march (first hit) and projections (composite, MIP) honour
//! `SceneVolume::rotation` (world-from-volume axes, from NRRD `space directions`) as the CPU
//! reference renderer does, for a 90-degree turn, an oblique turn and a mirrored frame; the
//! turned render differs from the unturned one; and moving the origin moves the image.
mod common;
use glam::{DMat3, DQuat, DVec3, Vec3};
use voxen::quality::metrics::{flip, to_rgb};
use voxen::reference::render_simple;
use voxen::render::headless::Headless;
use voxen::scene::{Camera, Scene, SceneVolume};
use voxen::settings::{RenderSettings, ScalarMode, VoxelRenderMode, VoxelRenderSettings};
use voxen::voxel::grid::DensityGrid;
use voxen::vk::Gpu;

const W: u32 = 96;
const H: u32 = 54;
const DIMS: [u32; 3] = [40, 24, 16];

/// An asymmetric field (two blobs, one off-centre in +x +y -z, over a floor of 0.1) in a
/// non-cubic grid, so that any turn of the box or the data shows.
fn field() -> DensityGrid {
    DensityGrid::from_fn(DIMS, |p| {
        if p == [0, 0, 0] {
            return 0.0;
        }
        let q = Vec3::new(p[0] as f32 + 0.5, p[1] as f32 + 0.5, p[2] as f32 + 0.5);
        let a = (-(q - Vec3::new(14.0, 12.0, 8.0)).length_squared() / (2.0 * 16.0)).exp();
        let b = 0.7 * (-(q - Vec3::new(29.0, 16.0, 5.0)).length_squared() / (2.0 * 9.0)).exp();
        0.1 + 0.9 * (a + b).min(1.0)
    })
}

/// The field turned by `rot` about its centre, which stays at `centre`.
fn volume(rot: DMat3, centre: DVec3) -> SceneVolume {
    let half = DVec3::new(DIMS[0] as f64, DIMS[1] as f64, DIMS[2] as f64) * 0.5;
    SceneVolume::from_density("turned", &field(), centre - rot * half, DVec3::ONE).expect("volume").with_rotation(rot)
}

fn scene_of(v: SceneVolume) -> Scene {
    let mut s = Scene::new("placement");
    s.volumes.push(v);
    s.cameras.push(Camera::look_at("cam", DVec3::new(20.0, 30.0, 70.0), DVec3::ZERO, 45f32.to_radians()));
    s.add_default_lighting_and_camera();
    s
}

fn settings(scalar: ScalarMode) -> RenderSettings {
    let mut s = voxen::quality::knobs::sweep_base(&RenderSettings::default());
    s.voxel = VoxelRenderSettings { mode: VoxelRenderMode::RayMarch, scalar, iso: 0.45, ..s.voxel };
    s
}

fn engine(gpu: &Gpu, scene: &Scene, s: &RenderSettings, name: &str) -> image::RgbImage {
    let mut hl = Headless::new(gpu, W, H).expect("headless");
    hl.renderer.set_scene(scene, s).expect("scene");
    let img = to_rgb(&hl.render(scene, s, 2).expect("render"));
    drop(hl);
    common::assert_clean(gpu);
    let _ = img.save(common::out_dir().join(format!("placement_{name}.png")));
    img
}

fn mirrored() -> DMat3 {
    // Axes with a negative determinant (a header listing a flipped k direction): the z axis
    // is not cross(x, y).
    DMat3::from_quat(DQuat::from_rotation_x(0.6)) * DMat3::from_diagonal(DVec3::new(1.0, 1.0, -1.0))
}

#[test]
fn turned_volumes_match_the_reference_and_differ_from_unturned() {
    let Some(gpu) = common::gpu() else { return };
    let oblique = DMat3::from_quat(DQuat::from_axis_angle(DVec3::new(1.0, 2.0, 0.5).normalize(), 35f64.to_radians()));
    let quarter = DMat3::from_quat(DQuat::from_rotation_y(std::f64::consts::FRAC_PI_2));
    // (name, mode, axes, FLIP mean bound, FLIP max bound): first hits have hard voxel edges
    // (the reference 2 spp against 1 spp + FXAA), projections are smooth.
    let cases = [
        ("iso_quarter", ScalarMode::Iso, quarter, 0.06f32, 1.0f32),
        ("iso_oblique", ScalarMode::Iso, oblique, 0.06, 1.0),
        ("composite_oblique", ScalarMode::Accumulate, oblique, 0.03, 0.15),
        ("mip_quarter", ScalarMode::Mip, quarter, 0.03, 0.15),
        ("composite_mirrored", ScalarMode::Accumulate, mirrored(), 0.03, 0.15),
    ];
    for (name, mode, rot, mean_tol, max_tol) in cases {
        let s = settings(mode);
        let turned = scene_of(volume(rot, DVec3::ZERO));
        let reference = render_simple(&turned, &s, (W, H), 2, 0).final_srgb8();
        let _ = reference.save(common::out_dir().join(format!("placement_{name}_reference.png")));
        let gpu_turned = engine(&gpu, &turned, &s, name);
        let unturned = engine(&gpu, &scene_of(volume(DMat3::IDENTITY, DVec3::ZERO)), &s, &format!("{name}_unturned"));
        let same = flip(&reference, &gpu_turned).0;
        let control = flip(&reference, &unturned).0;
        println!(
            "{name} {W}x{H}: FLIP(reference, GPU) mean {:.4} p95 {:.4} max {:.4}; unturned GPU: mean {:.4} p95 {:.4}",
            same.mean, same.p95, same.max, control.mean, control.p95
        );
        assert!(same.mean < mean_tol && same.max <= max_tol, "{name}: GPU and reference disagree: {same:?}");
        assert!(control.mean > 1.5 * same.mean && control.p95 > 3.0 * same.p95, "{name}: the turn does not show: {control:?} vs {same:?}");
    }
}

#[test]
fn moving_the_origin_moves_the_image_by_the_same_pixels() {
    let Some(gpu) = common::gpu() else { return };
    let s = settings(ScalarMode::Accumulate);
    let rot = DMat3::from_quat(DQuat::from_rotation_z(0.4));
    // A camera straight down -z: a shift along x moves the image sideways.
    let at = |centre: DVec3| {
        let mut sc = Scene::new("shift");
        sc.volumes.push(volume(rot, centre));
        sc.cameras.push(Camera::look_at("cam", DVec3::new(0.0, 0.0, 80.0), DVec3::ZERO, 45f32.to_radians()));
        sc.add_default_lighting_and_camera();
        sc
    };
    let base = engine(&gpu, &at(DVec3::ZERO), &s, "shift_0");
    let moved = engine(&gpu, &at(DVec3::new(8.0, 0.0, 0.0)), &s, "shift_8");
    let reference = render_simple(&at(DVec3::new(8.0, 0.0, 0.0)), &s, (W, H), 2, 0).final_srgb8();
    let same = flip(&reference, &moved).0;
    let control = flip(&reference, &base).0;
    println!("shifted origin {W}x{H}: FLIP(reference, GPU) mean {:.4} max {:.4}; unshifted: mean {:.4}", same.mean, same.max, control.mean);
    assert!(same.mean < 0.03 && same.max < 0.15, "{same:?}");
    assert!(control.mean > 2.5 * same.mean, "the shift does not show: {control:?}");
}

#[test]
fn push_axes_round_trip_every_rotation_and_mirror() {
    use voxen::gpu_types::VolumePush;
    let mut cases: Vec<DMat3> = vec![DMat3::IDENTITY, mirrored(), DMat3::from_diagonal(DVec3::new(-1.0, 1.0, 1.0))];
    // Half turns (the quaternion's w is 0: the largest component is stored implicitly) and
    // an oblique sweep.
    for axis in [DVec3::X, DVec3::Y, DVec3::Z, DVec3::new(1.0, 1.0, 0.0).normalize()] {
        for deg in [0.0f64, 30.0, 90.0, 179.9, 180.0, 270.0] {
            cases.push(DMat3::from_quat(DQuat::from_axis_angle(axis, deg.to_radians())));
        }
    }
    for r in cases {
        let mut p = VolumePush { dims: [4, 4, 4, voxen::gpu_types::VOLUME_SCALAR], ..Default::default() };
        p.set_axes(r.as_mat3());
        let back = p.axes();
        let err = (back - r.as_mat3()).to_cols_array().iter().fold(0.0f32, |m, e| m.max(e.abs()));
        assert!(err < 1e-5, "{r}: decoded {back}, error {err}");
        assert_eq!(p.dims[3] & voxen::gpu_types::VOLUME_SCALAR, voxen::gpu_types::VOLUME_SCALAR, "flags kept");
    }
}

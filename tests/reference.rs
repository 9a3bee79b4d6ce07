//! The CPU reference renderer: analytic checks (exact shadows, AO with the SSAO radius against
//! the closed form under an infinite occluder, how the final image is composed), convergence,
//! and a like-for-like comparison with the engine (lavapipe, validation on).
mod common;
use glam::{DAffine3, DVec3, Vec3};
use voxen::quality::metrics::{flip, shadow_mismatch, to_rgb};
use voxen::reference::render_simple;
use voxen::render::headless::Headless;
use voxen::scene::{primitives, Camera, Light, Material, Model, Node, Scene};
use voxen::settings::RenderSettings;

/// A 100 x 100 floor lit by a shadow-casting sun straight down, seen from 1 m above; with
/// `roof`, the same plane 2 m above the floor.
fn floor_scene(roof: bool) -> Scene {
    let mut s = Scene::new("floor");
    s.materials.push(Material { base_color: [0.8, 0.8, 0.8, 1.0], diffuse: [0.8; 3], double_sided: true, ..Material::default() });
    s.meshes.push(primitives::plane(100.0, 100.0, 1, 1, 1.0));
    s.nodes.push(Node::new("floor", DAffine3::IDENTITY).with_meshes(vec![0]));
    let mut roots = vec![0];
    if roof {
        s.nodes.push(Node::new("roof", DAffine3::from_translation(DVec3::new(0.0, 2.0, 0.0))).with_meshes(vec![0]));
        roots.push(1);
    }
    s.models.push(Model::new("m", roots));
    let mut sun = Light::directional("sun", Vec3::NEG_Y, Vec3::ONE, 1.0);
    sun.casts_shadow = true;
    s.lights.push(sun);
    s.cameras.push(Camera::look_at("c", DVec3::new(0.0, 1.0, 0.3), DVec3::ZERO, 50f32.to_radians()));
    s
}

fn centre<T: Copy>(v: &[T], w: usize, h: usize) -> Vec<T> {
    let mut out = Vec::new();
    for y in h / 2 - 3..h / 2 + 3 {
        for x in w / 2 - 3..w / 2 + 3 {
            out.push(v[y * w + x]);
        }
    }
    out
}

#[test]
fn exact_shadows_and_ao_match_the_closed_form() {
    let mut settings = RenderSettings::default();
    // Roof at height 2, AO radius 4: a cosine-weighted ray reaches the roof within the radius
    // when cos(theta) > 2/4, which has probability 1 - 0.5^2 = 0.75; visibility 0.25, AO term
    // 0.25^strength (2) = 0.0625.
    settings.ssao.radius = 4.0;
    let (w, h) = (32u32, 18u32);
    let open = render_simple(&floor_scene(false), &settings, (w, h), 48, 1);
    let roofed = render_simple(&floor_scene(true), &settings, (w, h), 48, 2);
    let k = settings.shadow.strength;
    for i in 0..(w * h) as usize {
        assert_eq!(open.sun_visibility[i], 1.0, "nothing blocks the sun: pixel {i}");
        assert_eq!(open.ao[i], 1.0, "nothing within the radius: pixel {i}");
        assert_eq!(roofed.sun_visibility[i], 0.0, "the roof blocks the sun: pixel {i}");
        assert!(open.coverage[i] == 1.0 && roofed.coverage[i] == 1.0);
        // Composition: final = ambient x AO + direct (x (1 - strength) in shadow).
        let ambient = open.final_hdr[i] - open.direct[i];
        let expect = ambient * roofed.ao[i] + open.direct[i] * (1.0 - k);
        assert!((roofed.final_hdr[i] - expect).abs().max_element() < 0.02 * expect.max_element().max(0.1), "pixel {i}: {} vs {expect}", roofed.final_hdr[i]);
        assert!((roofed.direct[i] - open.direct[i] * (1.0 - k)).abs().max_element() < 1e-3);
    }
    // Direct light of a white-ish Lambertian floor under a unit sun: albedo 0.8 x n.l 1, plus
    // a Blinn-Phong highlight of at most the specular 0.5.
    let d = centre(&open.direct, w as usize, h as usize);
    assert!(d.iter().all(|c| c.x >= 0.79 && c.x <= 1.31), "{d:?}");
    let ao = centre(&roofed.ao, w as usize, h as usize);
    let mean = ao.iter().sum::<f32>() / ao.len() as f32;
    assert!((mean - 0.0625).abs() < 0.02, "AO under the roof {mean}, closed form 0.0625");
    // The AO image is what the final image's ambient uses: a roof without AO would be brighter.
    assert!(roofed.ao.iter().all(|&a| a < 0.3));
}

#[test]
fn converges_as_samples_double() {
    // FLIP between independent renders at N and 2N spp falls as N grows.
    let scene = voxen::scene::demo_scene();
    let s = RenderSettings::default();
    let size = (64, 36);
    let at = |n: u32, seed: u64| render_simple(&scene, &s, size, n, seed).final_srgb8();
    let e_low = flip(&at(1, 1), &at(2, 2)).0.mean;
    let e_high = flip(&at(16, 3), &at(32, 4)).0.mean;
    assert!(e_high < e_low * 0.6, "FLIP(16 vs 32 spp) {e_high} should be well below FLIP(1 vs 2) {e_low}");
    assert!(e_high < 0.08, "{e_high}");
}

#[test]
fn reference_matches_the_engine_like_for_like() {
    let Some(gpu) = common::gpu() else { return };
    let scene = voxen::scene::demo_scene();
    let (w, h) = (128u32, 72u32);
    let s = RenderSettings::default();
    let reference = render_simple(&scene, &s, (w, h), 16, 0);
    let ref_img = reference.final_srgb8();
    let _ = ref_img.save(common::out_dir().join("reference_demo.png"));
    let mut hl = Headless::new(&gpu, w, h).expect("headless");
    hl.renderer.set_scene(&scene, &s).expect("scene");
    let engine_rgba = hl.render(&scene, &s, 2).expect("render");
    let engine = to_rgb(&engine_rgba);
    let _ = engine.save(common::out_dir().join("reference_demo_engine.png"));
    let same = flip(&ref_img, &engine).0;
    // Negative control: the engine from a camera 0.5 m to the side.
    let mut moved = scene.clone();
    if let Some(c) = moved.active_camera_mut() {
        c.position += DVec3::new(0.5, 0.0, 0.0);
    }
    let other = to_rgb(&hl.render(&moved, &s, 2).expect("render"));
    let shifted = flip(&ref_img, &other).0;
    // Shadows off in the engine: further from the reference (which has exact shadows).
    let no_shadow = RenderSettings { shadow: voxen::settings::ShadowSettings { enabled: false, ..s.shadow }, ..s };
    let unshadowed_rgba = hl.render(&scene, &no_shadow, 2).expect("render");
    let without = flip(&ref_img, &to_rgb(&unshadowed_rgba)).0;
    // Shadow state: where the engine's shadow map darkens the frame vs where rays see the sun.
    let (mismatch, counted) = shadow_mismatch(&engine_rgba, &unshadowed_rgba, &reference.sun_visibility, 3.0);
    let mut vis = image::RgbImage::new(w, h);
    for (i, px) in vis.pixels_mut().enumerate() {
        let (a, b) = (engine_rgba.as_raw()[i * 4 + 1] as f32, unshadowed_rgba.as_raw()[i * 4 + 1] as f32);
        let v = reference.sun_visibility[i];
        let e = b - a > 3.0;
        let r = v.is_finite() && v < 0.5;
        px.0 = [if e { 255 } else { 0 }, if r { 255 } else { 0 }, if v.is_finite() { 60 } else { 0 }];
    }
    let _ = vis.save(common::out_dir().join("reference_demo_shadow_state.png"));
    let shadowed = reference.sun_visibility.iter().filter(|v| v.is_finite() && **v < 0.5).count();
    let coarse = RenderSettings { shadow: voxen::settings::ShadowSettings { resolution: 32, pcf_radius: 0, ..s.shadow }, ..s };
    let coarse_rgba = hl.render(&scene, &coarse, 2).expect("render");
    let (coarse_mismatch, _) = shadow_mismatch(&coarse_rgba, &unshadowed_rgba, &reference.sun_visibility, 3.0);
    drop(hl);
    common::assert_clean(&gpu);
    eprintln!("FLIP reference vs engine {same:?}; moved camera {shifted:?}; engine without shadows {without:?}; shadow state differs on {mismatch} of {counted} pixels (32-texel map: {coarse_mismatch}), reference shadowed {shadowed}");
    assert!(same.mean < 0.12, "the reference should render the engine's image: {same:?}");
    assert!(shifted.mean > same.mean * 1.5, "a moved camera must be further away: {shifted:?} vs {same:?}");
    assert!(without.mean > same.mean, "shadows must bring the engine closer to the reference: {without:?} vs {same:?}");
    let shadowed_fraction = shadowed as f32 / counted.max(1) as f32;
    assert!(shadowed_fraction > 0.01, "the demo has sun shadows: {shadowed} of {counted}");
    // No shadows at all would differ on every reference-shadowed pixel.
    assert!(mismatch < shadowed_fraction, "the shadow map puts shadows where rays find them: {mismatch} differ, {shadowed_fraction} shadowed");
    assert!(coarse_mismatch > mismatch * 1.3, "a 32-texel map misplaces more shadow: {coarse_mismatch} vs {mismatch}");
}

#[test]
fn reference_voxels_are_the_exact_dda_first_hit_and_match_the_ray_march() {
    let Some(gpu) = common::gpu() else { return };
    let Some(assets) = common::assets() else { return };
    let path = assets.join("vox/ephtracy_voxel-model/vox/character/chr_knight.vox");
    let scene = voxen::scene::load::load_scene_blocking(&path).expect("knight");
    assert!(scene.meshes.is_empty() && scene.volumes.len() == 1);
    let (w, h) = (160u32, 90u32);
    // As `bench quality` compares: auto exposure off (it adapts over frames).
    let s = voxen::quality::knobs::sweep_base(&RenderSettings::default());
    let reference = render_simple(&scene, &s, (w, h), 16, 0);
    let ref_img = reference.final_srgb8();
    let _ = ref_img.save(common::out_dir().join("reference_knight.png"));
    let mut hl = Headless::new(&gpu, w, h).expect("headless");
    hl.renderer.set_scene(&scene, &s).expect("scene");
    let engine = to_rgb(&hl.render(&scene, &s, 4).expect("render"));
    let _ = engine.save(common::out_dir().join("reference_knight_engine.png"));
    drop(hl);
    common::assert_clean(&gpu);
    let same = flip(&ref_img, &engine).0;
    // Negative control: a reference without the voxels (voxel mode off: sky only).
    let off = RenderSettings { voxel: voxen::settings::VoxelRenderSettings { mode: voxen::settings::VoxelRenderMode::Off, ..s.voxel }, ..s };
    let empty = flip(&render_simple(&scene, &off, (w, h), 8, 0).final_srgb8(), &engine).0;
    let covered = reference.final_srgb8().pixels().zip(render_simple(&scene, &off, (w, h), 1, 0).final_srgb8().pixels()).filter(|(a, b)| a != b).count();
    println!("knight {w}x{h}: FLIP(reference, engine) mean {:.4} p95 {:.4}; without voxels {:.4}; {covered} pixels show voxels", same.mean, same.p95, empty.mean);
    // Measured on lavapipe: mean 0.041, p95 0.22 (voxel edges: 16 spp against 1 spp + FXAA,
    // and SSAO against ray-traced AO in the creases); without voxels 0.150 (the knight covers
    // ~40% of the frame). The bound leaves 1.5x margin and stays far below the control.
    assert!(covered > (w * h / 20) as usize, "the reference shows almost no voxels: {covered} pixels");
    assert!(same.mean < 0.06, "reference and ray march disagree: FLIP mean {:.4}", same.mean);
    assert!(empty.mean > 2.0 * same.mean, "the voxels do not matter to the comparison ({:.4} vs {:.4})", empty.mean, same.mean);
}

#[test]
fn reference_composites_accumulated_volumes_as_the_converged_integral() {
    let Some(gpu) = common::gpu() else { return };
    let Some(assets) = common::assets() else { return };
    let path = assets.join("volumes/hydrogen_atom/hydrogenatom.dat");
    let scene = voxen::scene::load::load_scene_blocking(&path).expect("hydrogen atom");
    let (w, h) = (96u32, 54u32);
    let mut s = voxen::quality::knobs::sweep_base(&RenderSettings::default());
    s.voxel.scalar = voxen::settings::ScalarMode::Accumulate;
    let reference = render_simple(&scene, &s, (w, h), 2, 0).final_srgb8();
    let mut hl = Headless::new(&gpu, w, h).expect("headless");
    hl.renderer.set_scene(&scene, &s).expect("scene");
    let engine = to_rgb(&hl.render(&scene, &s, 2).expect("render"));
    drop(hl);
    common::assert_clean(&gpu);
    let same = flip(&reference, &engine).0;
    let off = RenderSettings { voxel: voxen::settings::VoxelRenderSettings { mode: voxen::settings::VoxelRenderMode::Off, ..s.voxel }, ..s };
    let empty = flip(&render_simple(&scene, &off, (w, h), 1, 0).final_srgb8(), &engine).0;
    println!("hydrogen accumulate {w}x{h}: FLIP(reference, march) mean {:.4} max {:.4}; without the volume: mean {:.4} max {:.4}", same.mean, same.max, empty.mean, empty.max);
    // Measured on lavapipe: mean 0.012, max 0.050; without the volume max 0.47. (The march's
    // step correction keeps this smooth field close to the integral even at 8-voxel steps:
    // FLIP max 0.047, so step size is not asserted on here; `bench quality` reports it.)
    assert!(same.mean < 0.03 && same.max < 0.15, "{same:?}");
    assert!(empty.max > 2.0 * same.max, "the volume does not matter to the comparison: {empty:?} vs {same:?}");
}

/// A 2×2 wall (quad facing +Z) with a 64×64 uv-coloured base map (red = u, green = v, so a
/// uv shift shows as a colour change) and a tiled height map (8×8 raised tiles, 2-texel grout
/// at depth 1), seen from 50° off its normal, lit from the front.
fn parallax_wall() -> Scene {
    use voxen::scene::{TextureData, TextureRef};
    let mut s = Scene::new("parallax_wall");
    s.textures.push(Some(TextureData::from_fn("uv", 64, 64, |x, y| [(x * 4) as u8, (y * 4) as u8, 60, 255])));
    s.textures.push(Some(TextureData::from_fn("tiles", 64, 64, |x, y| if x % 8 < 2 || y % 8 < 2 { [0, 0, 0, 255] } else { [255, 255, 255, 255] })));
    let mut m = Material { name: "wall".into(), base_color: [1.0; 4], roughness: 0.8, ..Default::default() };
    m.derive_blinn_phong();
    m.maps.base_color = Some(TextureRef::new(0, true));
    m.maps.height = Some(TextureRef::new(1, false));
    m.height_scale = 0.05;
    s.materials = vec![m];
    s.meshes = vec![primitives::quad(2.0, 2.0)];
    s.nodes = vec![Node::new("wall", DAffine3::IDENTITY).with_meshes(vec![0])];
    s.models = vec![Model::new("wall", vec![0])];
    let mut sun = Light::directional("sun", Vec3::new(0.3, -0.4, -1.0), Vec3::ONE, 1.5);
    sun.ambient = Vec3::splat(0.2);
    s.lights = vec![sun];
    let angle = 50f64.to_radians();
    s.cameras = vec![Camera::look_at("main", DVec3::new(1.6 * angle.sin(), 0.0, 1.6 * angle.cos()), DVec3::ZERO, 40f32.to_radians())];
    s
}

/// Parallax ground truth: with parallax on, the reference sees the wall's height field (it
/// differs from the flat surface), and the engine's parallax occlusion mapping is closer to it
/// than the flat wall, and closer with more layers (without the binary-search refinement):
/// FLIP mean and p95. Before the
/// cotangent-frame sign fix in `gbuffer.frag` the engine's parallax was further from this
/// reference than the flat wall (it showed the height field inverted).
#[test]
fn reference_parallax_is_the_height_field_hit_and_the_error_falls_with_steps() {
    let Some(gpu) = common::gpu() else { return };
    let (w, h) = (160u32, 160u32);
    let scene = parallax_wall();
    let mut base = voxen::quality::knobs::sweep_base(&RenderSettings::default());
    (base.ssao.enabled, base.ssao.strength, base.shadow.enabled, base.fxaa.enabled) = (false, 0.0, false, false);
    let mut on = base;
    on.parallax.enabled = true;
    let flat_ref = render_simple(&scene, &base, (w, h), 16, 0).final_srgb8();
    let par_ref = render_simple(&scene, &on, (w, h), 16, 0).final_srgb8();
    let _ = par_ref.save(common::out_dir().join("reference_parallax_wall.png"));
    let refs_differ = flip(&flat_ref, &par_ref).0;
    let mut hl = Headless::new(&gpu, w, h).expect("headless");
    hl.renderer.set_scene(&scene, &base).expect("scene");
    let mut render = |name: &str, enabled: bool, layers: u32, refinement: u32| {
        let mut s = base;
        s.parallax = voxen::settings::ParallaxSettings { enabled, min_steps: (layers / 4).max(1), max_steps: layers, refinement_steps: refinement, ..s.parallax };
        let img = to_rgb(&hl.render(&scene, &s, 2).expect("render"));
        let _ = img.save(common::out_dir().join(format!("reference_parallax_wall_engine_{name}.png")));
        flip(&par_ref, &img).0
    };
    let (off, four, sixty_four, refined) = (render("off", false, 32, 4), render("4", true, 4, 0), render("64", true, 64, 0), render("32r4", true, 32, 4));
    drop(hl);
    common::assert_clean(&gpu);
    let f = |x: &voxen::quality::metrics::FlipStats| format!("mean {:.4} p95 {:.4}", x.mean, x.p95);
    println!("parallax wall {w}x{h}: flat vs height-mapped reference {}; engine vs the height-mapped reference: flat {}, 4 layers {}, 64 layers {}, 32 layers + 4 refinement {}", f(&refs_differ), f(&off), f(&four), f(&sixty_four), f(&refined));
    assert!(refs_differ.mean > 0.05, "parallax does not show in the reference: {refs_differ:?}");
    assert!(off.mean > 2.0 * refined.mean && off.p95 > refined.p95, "the flat wall is about as close to the parallax reference as parallax mapping: {off:?} vs {refined:?}");
    // Measured on lavapipe: 4 layers mean 0.0333 p95 0.111, 64 layers 0.0312 / 0.0997 (the
    // secant step between the last two layers already places most hits; renders are
    // deterministic, so the ordering is a stable check).
    assert!(four.mean > sixty_four.mean && four.p95 > sixty_four.p95, "the error does not fall with the layer count: 4 layers {four:?}, 64 layers {sixty_four:?}");
}

/// The clip plane (and box) in the reference's accumulated-volume integral: the clipped march
/// matches the clipped reference (FLIP mean and max), and the clipped images differ from the
/// unclipped ones (the clip is visible and the comparison sees it).
#[test]
fn reference_honours_the_volume_clip_plane_and_box() {
    let Some(gpu) = common::gpu() else { return };
    let Some(assets) = common::assets() else { return };
    let scene = voxen::scene::load::load_scene_blocking(&assets.join("volumes/hydrogen_atom/hydrogenatom.dat")).expect("hydrogen atom");
    let (w, h) = (96u32, 54u32);
    let mut s = voxen::quality::knobs::sweep_base(&RenderSettings::default());
    s.voxel.scalar = voxen::settings::ScalarMode::Accumulate;
    let mut clipped = s;
    // Keep the half x >= 0.5 (volume-normalised) and cut a little off the top with the box.
    clipped.voxel.clip.plane = Some([1.0, 0.0, 0.0, 0.5]);
    clipped.voxel.clip.box_max = [1.0, 0.85, 1.0];
    let mut hl = Headless::new(&gpu, w, h).expect("headless");
    hl.renderer.set_scene(&scene, &s).expect("scene");
    let engine_full = to_rgb(&hl.render(&scene, &s, 2).expect("render"));
    let engine_clip = to_rgb(&hl.render(&scene, &clipped, 2).expect("render"));
    drop(hl);
    common::assert_clean(&gpu);
    let ref_full = render_simple(&scene, &s, (w, h), 2, 0).final_srgb8();
    let ref_clip = render_simple(&scene, &clipped, (w, h), 2, 0).final_srgb8();
    let _ = ref_clip.save(common::out_dir().join("reference_clip_plane.png"));
    let _ = engine_clip.save(common::out_dir().join("reference_clip_plane_engine.png"));
    let same = flip(&ref_clip, &engine_clip).0;
    let unclipped_ref = flip(&ref_full, &engine_clip).0;
    let effect = flip(&engine_full, &engine_clip).0;
    println!("hydrogen clipped {w}x{h}: FLIP(clipped reference, clipped march) mean {:.4} p95 {:.4} max {:.4}; against the unclipped reference mean {:.4} max {:.4}; clipped vs unclipped march mean {:.4} max {:.4}", same.mean, same.p95, same.max, unclipped_ref.mean, unclipped_ref.max, effect.mean, effect.max);
    assert!(effect.max > 0.3, "the clip does not show: {effect:?}");
    assert!(same.mean < 0.03 && same.max < 0.15, "clipped reference and march disagree: {same:?}");
    assert!(unclipped_ref.max > 2.0 * same.max && unclipped_ref.mean > 2.0 * same.mean, "the reference's clip does not matter to the comparison: {unclipped_ref:?} vs {same:?}");

    // The same clip on the iso surface (the solid first-hit path, `reference::volumes`): the
    // cut is flat where the ray enters through the plane or a clipped box face.
    let (mut iso, mut iso_clip) = (s, clipped);
    iso.voxel.scalar = voxen::settings::ScalarMode::Iso;
    iso_clip.voxel.scalar = voxen::settings::ScalarMode::Iso;
    let mut hl = Headless::new(&gpu, w, h).expect("headless");
    hl.renderer.set_scene(&scene, &iso).expect("scene");
    let e_full = to_rgb(&hl.render(&scene, &iso, 2).expect("render"));
    let e_clip = to_rgb(&hl.render(&scene, &iso_clip, 2).expect("render"));
    drop(hl);
    common::assert_clean(&gpu);
    let r_full = render_simple(&scene, &iso, (w, h), 4, 0).final_srgb8();
    let r_clip = render_simple(&scene, &iso_clip, (w, h), 4, 0).final_srgb8();
    let _ = r_clip.save(common::out_dir().join("reference_clip_iso.png"));
    let _ = e_clip.save(common::out_dir().join("reference_clip_iso_engine.png"));
    let (same, unclipped_ref, effect, full) = (flip(&r_clip, &e_clip).0, flip(&r_full, &e_clip).0, flip(&e_full, &e_clip).0, flip(&r_full, &e_full).0);
    println!("hydrogen iso clipped {w}x{h}: FLIP(clipped reference, clipped march) mean {:.4} p95 {:.4} max {:.4}; against the unclipped reference mean {:.4} max {:.4}; clipped vs unclipped march mean {:.4} max {:.4}; unclipped reference vs march mean {:.4} max {:.4}", same.mean, same.p95, same.max, unclipped_ref.mean, unclipped_ref.max, effect.mean, effect.max, full.mean, full.max);
    assert!(effect.max > 0.3, "the iso clip does not show: {effect:?}");
    // Measured on lavapipe: clipped pair mean 0.012 / max 0.19 (the unclipped pair: 0.013 /
    // 0.20, iso-surface edges); the unclipped reference against the clipped march max 0.93.
    // The surface covers few pixels, so the means differ little: max is the figure.
    assert!(same.mean < 0.03 && same.max < 0.3, "clipped iso reference and march disagree: {same:?}");
    assert!(unclipped_ref.max > 2.0 * same.max, "the reference's iso clip does not matter to the comparison: {unclipped_ref:?} vs {same:?}");
}

/// The first-hit depth metric of `voxel.steps` (`quality::first_hit`): the ray march's G-buffer
/// depth, read back at full precision by the graph's depth readback pass and turned into eye
/// distances, against the reference's exact DDA first hit along the same pixel-centre rays.
/// At 512 steps the march is the same exact DDA (error ~0, silhouettes agree); at 8 steps it
/// loses voxels (one-sided pixels); the knight moved 2 voxels away from the fixed camera puts
/// the error near 2 voxels (the metric sees depth, not only coverage).
#[test]
fn first_hit_depth_error_in_voxels_against_the_exact_dda() {
    use voxen::quality::first_hit::{engine_distances, first_hit_error};
    use voxen::reference::first_hit::FirstHitImage;
    let Some(gpu) = common::gpu() else { return };
    let Some(assets) = common::assets() else { return };
    let path = assets.join("vox/ephtracy_voxel-model/vox/character/chr_knight.vox");
    let scene = voxen::scene::load::load_scene_blocking(&path).expect("knight");
    assert!(scene.meshes.is_empty() && scene.volumes.len() == 1);
    let (w, h) = (96u32, 54u32);
    let base = voxen::quality::knobs::sweep_base(&RenderSettings::default());
    let reference = FirstHitImage::render(&scene, &base, (w, h));
    let voxel_pixels = reference.voxel_pixels();
    assert!(voxel_pixels > (w * h / 20) as usize, "the knight covers {voxel_pixels} pixels");
    let mut hl = Headless::new(&gpu, w, h).expect("headless");
    hl.renderer.set_scene(&scene, &base).expect("scene");
    let measure = |hl: &mut Headless, scene: &Scene, steps: u32| {
        let mut s = base;
        s.voxel.max_steps = steps;
        let (_, depth) = hl.render_with_depth(scene, &s, 2).expect("render");
        assert_eq!(depth.len(), (w * h) as usize);
        assert!(depth.iter().all(|z| z.is_finite() && (0.0..=1.0).contains(z)), "reverse-Z depth in 0..1");
        first_hit_error(&engine_distances(&depth, &reference), &reference).expect("voxels in view")
    };
    let fine = measure(&mut hl, &scene, 512);
    let coarse = measure(&mut hl, &scene, 8);
    let mut moved = scene.clone();
    let vs = moved.volumes[0].voxel_size.x;
    // The camera the frame uses (the scene's or the default one) stays where it is.
    let forward = voxen::render::extract::camera_of(&moved).forward().as_dvec3();
    moved.volumes[0].origin += forward * (2.0 * vs);
    hl.renderer.set_scene(&moved, &base).expect("moved scene");
    let shifted = measure(&mut hl, &moved, 512);
    drop(hl);
    common::assert_clean(&gpu);
    println!("knight {w}x{h} ({voxel_pixels} voxel pixels): 512 steps {fine:?}");
    println!("knight 8 steps {coarse:?}");
    println!("knight moved 2 voxels {shifted:?}");
    // Measured on lavapipe: see DESIGN-NOTES ("First-hit depth error"). The exact march agrees
    // to float precision (bound 0.05 voxel, p95 0.1) and on nearly every silhouette pixel.
    assert!(fine.both > voxel_pixels * 9 / 10, "{fine:?}");
    assert!(fine.mean < 0.05 && fine.p95 < 0.1, "512 steps: {fine:?}");
    assert!(fine.mismatch < 0.02, "512 steps: {fine:?}");
    // 8 steps lose voxels: the mismatch and the ranked (capped) figure are clearly larger.
    // (Measured: 6 of 606 pixels, 0.0099; the pixels that still hit are exact.)
    assert!(coarse.mismatch > 0.005 && coarse.mismatch > 5.0 * fine.mismatch, "8 steps: {coarse:?} vs {fine:?}");
    assert!(coarse.capped > 2.0 * fine.capped + 0.04, "8 steps: {coarse:?} vs {fine:?}");
    // A 2-voxel displacement along the view axis: about 2 voxels of error where both hit.
    assert!(shifted.mean > 1.5 && shifted.mean < 3.0 && shifted.mean > 20.0 * fine.mean.max(0.01), "moved 2 voxels: {shifted:?}");
}

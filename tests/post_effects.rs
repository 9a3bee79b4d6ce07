//! Post-processing, HDR and sky: bloom (golden, bounded spread, NaN/Inf/fp16-overflow
//! sanitisation on a synthetic HDR input), auto exposure, the colour-grading LUT, the sky, and
//! quality presets; turning an effect off removes its passes and its transient memory.
mod common;
use voxen::graph::PassId;
use voxen::graph::{Executor, Graph, ImportedImage};
use voxen::render::headless::Headless;
use voxen::render::passes::bloom::BloomPass;
use voxen::render::passes::readback;
use voxen::render::passes::tonemap::{TonemapInputs, TonemapPass};
use voxen::render::post_assets::{sampled_import, PostImages};
use voxen::scene::demo::demo_scene;
use voxen::settings::{BloomSettings, DebugChannel, FxaaSettings, RenderSettings, TonemapSettings, View};
use voxen::shaders::ShaderLibrary;
use voxen::vk::{raw as vk, Access, Buffer, Gpu, Image, ImageInfo, MemoryLocation};


/// Stated effect sizes: the fraction of pixels each golden must change visibly (FLIP > 0.1)
/// against the same render without the effect. Measured on lavapipe: bloom 11.9%, warm LUT
/// 100%, sun disc (vs the flat background) 1.67%; the bounds are about half of that.
const BLOOM_VISIBLE: f32 = 0.05;
const LUT_VISIBLE: f32 = 0.5;
const SUN_VISIBLE: f32 = 0.008;

fn luminance(p: &image::Rgba<u8>) -> f32 {
    0.2126 * p[0] as f32 + 0.7152 * p[1] as f32 + 0.0722 * p[2] as f32
}

fn no_fxaa() -> RenderSettings {
    RenderSettings { fxaa: FxaaSettings { enabled: false, ..Default::default() }, ..Default::default() }
}

fn bloom_on(base: RenderSettings) -> RenderSettings {
    RenderSettings { bloom: BloomSettings { enabled: true, ..base.bloom }, ..base }
}

fn passes(h: &Headless) -> Vec<PassId> {
    h.renderer.gpu_timings().iter().map(|(p, _)| *p).collect()
}

/// Pixels set in `mask` grown by `r` (Chebyshev distance).
fn dilate(mask: &[bool], w: u32, h: u32, r: i32) -> Vec<bool> {
    let mut out = vec![false; mask.len()];
    for y in 0..h as i32 {
        for x in 0..w as i32 {
            if !mask[(y * w as i32 + x) as usize] {
                continue;
            }
            for yy in (y - r).max(0)..=(y + r).min(h as i32 - 1) {
                for xx in (x - r).max(0)..=(x + r).min(w as i32 - 1) {
                    out[(yy * w as i32 + xx) as usize] = true;
                }
            }
        }
    }
    out
}

#[test]
fn bloom_glows_around_bright_emissive_and_shows_in_xray() {
    let Some(gpu) = common::gpu() else { return };
    // The demo with its emissive box made bright (HDR radiance ~ 16 x its texture).
    let mut scene = demo_scene();
    scene.materials[4].emissive_strength = 16.0;
    let (w, h) = (160, 90);
    let mut hl = Headless::new(&gpu, w, h).expect("headless");
    let off = no_fxaa();
    hl.renderer.set_scene(&scene, &off).expect("upload");
    let plain = hl.render(&scene, &off, 1).expect("render");
    assert!(!passes(&hl).iter().any(|p| matches!(p, PassId::BloomBright | PassId::BloomBlur { .. })));
    let on = bloom_on(off);
    let bloomed = hl.render(&scene, &on, 1).expect("render");
    let names = passes(&hl);
    assert!(names.contains(&PassId::BloomBright) && names.iter().filter(|p| matches!(p, PassId::BloomBlur { .. })).count() == 2 * on.bloom.passes as usize, "{names:?}");
    // Bloom only adds light, and a visible amount of it.
    let darker = plain.pixels().zip(bloomed.pixels()).filter(|(a, b)| luminance(b) + 1.0 < luminance(a)).count();
    let brighter: Vec<bool> = plain.pixels().zip(bloomed.pixels()).map(|(a, b)| luminance(b) > luminance(a) + 4.0).collect();
    let n_brighter = brighter.iter().filter(|&&b| b).count();
    assert_eq!(darker, 0, "bloom never removes light");
    assert!(n_brighter > 150, "visible glow: {n_brighter} pixels brighter");
    // The glow surrounds the emissive box: brightened pixels outside any emitter exist next to it.
    let emissive = hl.render(&scene, &RenderSettings { view: View::Xray(DebugChannel::Emissive), ..off }, 1).expect("xray");
    let emitters: Vec<bool> = emissive.pixels().map(|p| luminance(p) > 40.0).collect();
    let halo = brighter.iter().zip(&emitters).filter(|(b, e)| **b && !**e).count();
    assert!(halo > 50, "glow outside the emitters: {halo}");
    common::golden::check_effect("post_bloom", &bloomed, &plain, BLOOM_VISIBLE, 0.02).unwrap_or_else(|e| panic!("{e}"));
    // Xray views of the bright pass and the blurred bloom.
    let bright = hl.render(&scene, &RenderSettings { view: View::Xray(DebugChannel::BloomBright), ..on }, 1).expect("xray");
    let blurred = hl.render(&scene, &RenderSettings { view: View::Xray(DebugChannel::Bloom), ..on }, 1).expect("xray");
    let lit = |img: &image::RgbaImage| img.pixels().filter(|p| luminance(p) > 8.0).count();
    assert!(lit(&bright) > 20 && lit(&blurred) > lit(&bright), "bright {} blurred {}", lit(&bright), lit(&blurred));
    common::golden::check("post_bloom_bright", &bright, 0.02).unwrap_or_else(|e| panic!("{e}"));
    common::golden::check("post_bloom_blur", &blurred, 0.02).unwrap_or_else(|e| panic!("{e}"));
    hl.finish().expect("finish");
    drop(hl);
    common::assert_clean(&gpu);
}

/// Runs bloom + tonemap on a synthetic RGBA32F HDR image; returns the tone-mapped RGBA8 output
/// and the blurred bloom read back as f16 bits.
fn bloom_synthetic(gpu: &Gpu, w: u32, h: u32, hdr: &[[f32; 4]], s: &BloomSettings) -> (image::RgbaImage, Vec<u16>) {
    let shaders = ShaderLibrary::builtin().expect("shaders");
    let bloom = BloomPass::new(gpu, &shaders).expect("bloom");
    let tonemap = TonemapPass::new(gpu, &shaders, vk::Format::R8G8B8A8_SRGB).expect("tonemap");
    let post = PostImages::new(gpu).expect("post");
    let input = gpu
        .upload_image("test.hdr", ImageInfo::d2(vk::Format::R32G32B32A32_SFLOAT, w, h, vk::ImageUsageFlags::SAMPLED), bytemuck::cast_slice(hdr))
        .expect("upload");
    let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC;
    let target = Image::new(gpu, "test.target", ImageInfo::d2(vk::Format::R8G8B8A8_SRGB, w, h, usage)).expect("target");
    let out_buf = Buffer::new(gpu, "test.out", (w * h * 4) as u64, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu).expect("buf");
    let (bw, bh) = (w / s.factor(), h / s.factor());
    let bloom_buf = Buffer::new(gpu, "test.bloom", (bw * bh * 8) as u64, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu).expect("buf");
    let mut exec = Executor::new(gpu, 1).expect("executor");
    let mut g = Graph::new(vk::Extent2D { width: w, height: h });
    let hdr_h = g.import("test.hdr", sampled_import(&input));
    let lut = g.import("post.lut", sampled_import(&post.lut));
    let mut out = g.import(
        "test.target",
        ImportedImage {
            image: target.raw,
            view: target.view,
            format: target.info.format,
            extent: target.extent2d(),
            initial_layout: vk::ImageLayout::UNDEFINED,
            initial_stages: vk::PipelineStageFlags2::ALL_COMMANDS,
            initial_access: vk::AccessFlags2::empty(),
        },
    );
    let b = bloom.add(&mut g, &hdr_h, s);
    let ts = TonemapSettings::default();
    tonemap.add(&mut g, TonemapInputs { hdr: &hdr_h, lut: &lut, bloom: Some((&b.bloom, s.strength)), exposure: None }, &mut out, &ts);
    readback::add(&mut g, &out, &out_buf);
    readback::add(&mut g, &b.bloom, &bloom_buf);
    g.export(&out, Access::TransferSrc);
    gpu.one_shot(|rec| exec.execute(g, rec, 0).map(|_| ())).expect("execute");
    let img = image::RgbaImage::from_raw(w, h, out_buf.read().expect("read").to_vec()).expect("size");
    let bits: Vec<u16> = bytemuck::pod_collect_to_vec(out_buf_read(&bloom_buf).as_slice());
    (img, bits)
}

fn out_buf_read(b: &Buffer) -> Vec<u8> {
    b.read().expect("read").to_vec()
}

fn f16_to_f32(h: u16) -> f32 {
    let (sign, exp, man) = ((h >> 15) as u32, ((h >> 10) & 0x1f) as u32, (h & 0x3ff) as u32);
    let v = match exp {
        0 => man as f32 * 2f32.powi(-24),
        31 => if man == 0 { f32::INFINITY } else { f32::NAN },
        e => (1.0 + man as f32 / 1024.0) * 2f32.powi(e as i32 - 15),
    };
    if sign == 1 { -v } else { v }
}

#[test]
fn bloom_is_bounded_and_sanitises_nan_inf_and_fp16_max() {
    let Some(gpu) = common::gpu() else { return };
    for quarter_resolution in [false, true] {
        let s = BloomSettings { enabled: true, quarter_resolution, ..Default::default() };
        bloom_bounded_case(&gpu, &s);
    }
    common::assert_clean(&gpu);
}

fn bloom_bounded_case(gpu: &Gpu, s: &BloomSettings) {
    let gpu = gpu.clone();
    let s = *s;
    let (w, h) = (160u32, 96u32);
    let background = [0.3f32, 0.3, 0.3, 1.0];
    let clean = vec![background; (w * h) as usize];
    let mut dirty = clean.clone();
    let at = |x: u32, y: u32| (y * w + x) as usize;
    let hot = [(30u32, 30u32, 65504.0f32), (100, 70, 1.0e9)];
    let bad = [(130u32, 20u32, f32::NAN), (130, 80, f32::INFINITY), (60, 80, f32::NEG_INFINITY)];
    for &(x, y, v) in &hot {
        dirty[at(x, y)] = [v, v, v, 1.0];
    }
    let hot_only = dirty.clone();
    for &(x, y, v) in &bad {
        dirty[at(x, y)] = [v, v, v, 1.0];
    }
    let (a, _) = bloom_synthetic(&gpu, w, h, &clean, &s);
    let (b, bloom_bits) = bloom_synthetic(&gpu, w, h, &dirty, &s);
    let (c, _) = bloom_synthetic(&gpu, w, h, &hot_only, &s);
    // No NaN/Inf, nothing above the clamp, in the bloom image itself.
    let bloom: Vec<f32> = bloom_bits.iter().map(|&x| f16_to_f32(x)).collect();
    assert!(bloom.iter().all(|v| v.is_finite() && *v <= s.max_value), "bloom has non-finite or unclamped values");
    // Only the neighbourhood of the hot texels changes: gaussian support of `passes` blurs at
    // the bloom resolution, plus one bloom texel of bilinear upsampling.
    let radius = (s.factor() * (4 * s.passes + 2)) as i32;
    let mut hot_mask = vec![false; (w * h) as usize];
    for &(x, y, _) in &hot {
        hot_mask[at(x, y)] = true;
    }
    let near_hot = dilate(&hot_mask, w, h, radius);
    let mut changed = 0;
    for (i, (pa, pb)) in a.pixels().zip(b.pixels()).enumerate() {
        let (x, y) = (i as u32 % w, i as u32 / w);
        let is_bad = bad.iter().any(|&(bx, by, _)| (bx, by) == (x, y));
        if pa == pb || is_bad {
            continue;
        }
        changed += 1;
        assert!(near_hot[i], "pixel ({x},{y}) changed {pa:?} -> {pb:?}, {radius}+ px away from any hot texel");
        assert!(luminance(pb) >= luminance(pa), "bloom only adds light at ({x},{y})");
    }
    // The hot texels do bloom, but within their bounded area.
    let area = (2 * radius + 1).pow(2) as usize * hot.len();
    assert!(changed > 50 && changed <= area, "{changed} pixels changed (bound {area})");
    // A NaN/Inf texel does not spread: adding them changes nothing but their own pixels (which
    // count as 0 + bloom, never a NaN pattern).
    for (i, (pc, pb)) in c.pixels().zip(b.pixels()).enumerate() {
        let (x, y) = (i as u32 % w, i as u32 / w);
        let own = bad.iter().any(|&(bx, by, _)| (bx, by) == (x, y));
        assert!(own || pc == pb, "pixel ({x},{y}) changed by a non-finite texel: {pc:?} -> {pb:?}");
        assert!(!own || luminance(pb) <= luminance(pc), "a non-finite texel counts as 0, never as bright");
    }
    // The 65504 texel is clamped to `max_value` before blurring: the peak bloom stays below it.
    let peak = bloom.iter().cloned().fold(0.0f32, f32::max);
    assert!(peak > 0.1 && peak <= s.max_value / (s.factor() * s.factor()) as f32, "peak bloom {peak}");
}

#[test]
fn non_finite_material_values_stay_on_their_object() {
    let Some(gpu) = common::gpu() else { return };
    let (w, h) = (160, 90);
    let glow = 4; // the demo's emissive material
    let with_emissive = |e: f32| {
        let mut s = demo_scene();
        s.materials[glow].emissive = [e; 3];
        s.materials[glow].emissive_strength = 1.0;
        s
    };
    let mut hl = Headless::new(&gpu, w, h).expect("headless");
    let settings = bloom_on(RenderSettings::default());
    let reference = with_emissive(0.0);
    hl.renderer.set_scene(&reference, &settings).expect("upload");
    let base = hl.render(&reference, &settings, 1).expect("render");
    // Where the material is: the albedo xray with a distinct base colour.
    let albedo = RenderSettings { view: View::Xray(DebugChannel::Albedo), ..settings };
    let a0 = hl.render(&reference, &albedo, 1).expect("xray");
    let mut marked = with_emissive(0.0);
    marked.materials[glow].base_color = [1.0, 0.0, 1.0, 1.0];
    marked.materials[glow].maps.base_color = None;
    hl.renderer.set_scene(&marked, &settings).expect("upload");
    let a1 = hl.render(&marked, &albedo, 1).expect("xray");
    let object: Vec<bool> = a0.pixels().zip(a1.pixels()).map(|(p, q)| p != q).collect();
    let n_object = object.iter().filter(|&&b| b).count();
    assert!(n_object > 30, "the emissive box covers {n_object} pixels");
    // FXAA may blend one or two pixels across the object's silhouette.
    let allowed = dilate(&object, w, h, 2);
    let near_object = dilate(&object, w, h, (settings.bloom.factor() * (4 * settings.bloom.passes + 2)) as i32 + 2);
    for (name, v) in [("NaN", f32::NAN), ("+Inf", f32::INFINITY), ("1e30", 1.0e30), ("65504", 65504.0)] {
        let scene = with_emissive(v);
        hl.renderer.set_scene(&scene, &settings).expect("upload");
        let img = hl.render(&scene, &settings, 1).expect("render");
        let _ = img.save(common::out_dir().join(format!("post_nonfinite_{name}.png")));
        // A non-finite emissive is dropped on its own pixels; a huge finite one (stored as up to
        // fp16 max in the G-buffer) is clamped before blooming, so its glow stays within the
        // blur's support around the object.
        let region = if v.is_finite() { &near_object } else { &allowed };
        let outside = base.pixels().zip(img.pixels()).enumerate().filter(|(i, (p, q))| p != q && !region[*i]).count();
        assert_eq!(outside, 0, "{name} emissive changed {outside} pixels outside its allowed region");
        let black = img.pixels().zip(base.pixels()).filter(|(p, q)| luminance(p) + 30.0 < luminance(q)).count();
        assert!(v.is_nan() || v.is_infinite() || black == 0, "{name}: {black} pixels went dark");
    }
    hl.finish().expect("finish");
    drop(hl);
    common::assert_clean(&gpu);
}

fn mean_lum(img: &image::RgbaImage) -> f32 {
    img.pixels().map(luminance).sum::<f32>() / (img.width() * img.height()) as f32
}

/// The demo with every light, the ambient and the emissive scaled by `k`.
fn scaled_demo(k: f32) -> voxen::scene::Scene {
    let mut s = demo_scene();
    s.ambient *= k;
    for l in &mut s.lights {
        l.ambient *= k;
        l.diffuse *= k;
        l.specular *= k;
    }
    for m in &mut s.materials {
        m.emissive_strength *= k;
    }
    s
}

#[test]
fn auto_exposure_adapts_over_time_and_respects_its_clamps() {
    let Some(gpu) = common::gpu() else { return };
    let (normal, bright) = (scaled_demo(1.0), scaled_demo(6.0));
    let mut hl = Headless::new(&gpu, 96, 54).expect("headless");
    let manual = no_fxaa();
    let auto = RenderSettings { auto_exposure: voxen::settings::AutoExposureSettings { enabled: true, ..Default::default() }, ..manual };
    hl.renderer.set_scene(&normal, &auto).expect("upload");
    let n_manual = hl.render(&normal, &manual, 1).expect("render");
    assert!(!passes(&hl).iter().any(|p| matches!(p, PassId::ExposureReduce | PassId::ExposureAdapt)));
    hl.renderer.set_scene(&bright, &auto).expect("upload");
    let b_manual = hl.render(&bright, &manual, 1).expect("render");
    // First auto frame: no history, the exposure is the target at once.
    hl.renderer.set_scene(&normal, &auto).expect("upload");
    let n_auto = hl.render(&normal, &auto, 1).expect("render");
    let names = passes(&hl);
    assert!(names.contains(&PassId::ExposureReduce) && names.contains(&PassId::ExposureAdapt), "{names:?}");
    // The scene gets 6x brighter: one frame later the exposure has barely moved ...
    hl.renderer.set_scene(&bright, &auto).expect("upload");
    let b_first = hl.render(&bright, &auto, 1).expect("render");
    // ... two seconds later (120 frames at 60 Hz, speed 2/s) it has adapted.
    let b_adapted = hl.render(&bright, &auto, 120).expect("render");
    let (ln, lb, lnm, lbm, lb1) = (mean_lum(&n_auto), mean_lum(&b_adapted), mean_lum(&n_manual), mean_lum(&b_manual), mean_lum(&b_first));
    eprintln!("mean luminance: manual {lnm:.1} / {lbm:.1}, auto {ln:.1} -> first {lb1:.1} -> adapted {lb:.1}");
    assert!(lbm > lnm + 25.0, "manual exposure shows the brighter scene: {lnm} vs {lbm}");
    assert!((lb - ln).abs() < 0.12 * ln, "adapted exposure brings the bright scene back: {ln} vs {lb}");
    assert!(lb1 > lb + 15.0, "adaptation is gradual: first frame {lb1}, adapted {lb}");
    // The clamps: a minimum exposure above the target gives exactly that manual exposure.
    let floor = RenderSettings { auto_exposure: voxen::settings::AutoExposureSettings { min_exposure: 2.0, max_exposure: 2.0, ..auto.auto_exposure }, ..auto };
    let clamped = hl.render(&bright, &floor, 1).expect("render");
    let manual2 = hl.render(&bright, &RenderSettings { tonemap: TonemapSettings { exposure: 2.0, ..manual.tonemap }, ..manual }, 1).expect("render");
    let stats = common::golden::flip_pair("post_exposure_clamp", &clamped, &manual2);
    assert!(stats.mean < 0.002, "clamped auto exposure equals manual 2.0: {stats}");
    hl.finish().expect("finish");
    drop(hl);
    common::assert_clean(&gpu);
}

fn write_lut(dir: &std::path::Path, name: &str, f: impl Fn([f32; 3]) -> [f32; 3]) -> std::path::PathBuf {
    let path = dir.join(name);
    voxen::render::post_assets::lut_to_strip(&voxen::render::post_assets::lut_from_fn(f)).save(&path).expect("write LUT");
    path
}

fn with_lut(s: RenderSettings) -> RenderSettings {
    RenderSettings { tonemap: TonemapSettings { lut: true, ..s.tonemap }, ..s }
}

#[test]
fn lut_identity_invert_swap_grade_and_errors() {
    let Some(gpu) = common::gpu() else { return };
    let scene = demo_scene();
    let dir = common::temp_dir("lut");
    let mut hl = Headless::new(&gpu, 160, 90).expect("headless");
    let off = no_fxaa();
    hl.renderer.set_scene(&scene, &off).expect("upload");
    let plain = hl.render(&scene, &off, 1).expect("render");
    // The generated identity LUT (nothing loaded) leaves the image unchanged.
    let identity = hl.render(&scene, &with_lut(off), 1).expect("render");
    let stats = common::golden::flip_pair("post_lut_identity", &plain, &identity);
    let max_diff = plain.pixels().zip(identity.pixels()).flat_map(|(a, b)| (0..3).map(move |c| (a[c] as i32 - b[c] as i32).abs())).max().unwrap_or(0);
    // ~0: a few channel values round the other way (the sampler's sub-texel precision).
    assert!(stats.mean < 0.006 && max_diff <= 1, "identity LUT: {stats}, max channel difference {max_diff}");
    // And so does an identity strip loaded from a PNG.
    let id_path = write_lut(&dir, "identity.png", |c| c);
    hl.renderer.set_post_assets(&voxen::settings::PostAssets { lut: Some(id_path), ..Default::default() }).expect("load LUT");
    let loaded = hl.render(&scene, &with_lut(off), 1).expect("render");
    assert!(common::golden::flip_pair("post_lut_identity_png", &plain, &loaded).mean < 0.006);
    // Inverting (on the display-encoded colour): every channel becomes 255 - v.
    let inv = write_lut(&dir, "invert.png", |c| c.map(|x| 1.0 - x));
    hl.renderer.set_post_assets(&voxen::settings::PostAssets { lut: Some(inv), ..Default::default() }).expect("load LUT");
    let inverted = hl.render(&scene, &with_lut(off), 1).expect("render");
    let worst = plain.pixels().zip(inverted.pixels()).flat_map(|(a, b)| (0..3).map(move |c| (255 - a[c] as i32 - b[c] as i32).abs())).max().unwrap_or(0);
    assert!(worst <= 3, "inverted within {worst} levels");
    // Channel swap (r, g, b) -> (g, b, r).
    let swap = write_lut(&dir, "swap.png", |[r, g, b]| [g, b, r]);
    hl.renderer.set_post_assets(&voxen::settings::PostAssets { lut: Some(swap), ..Default::default() }).expect("load LUT");
    let swapped = hl.render(&scene, &with_lut(off), 1).expect("render");
    let worst = plain.pixels().zip(swapped.pixels()).map(|(a, b)| (0..3).map(|c| (a[(c + 1) % 3] as i32 - b[c] as i32).abs()).max().unwrap_or(0)).max().unwrap_or(0);
    assert!(worst <= 3, "channels swapped within {worst} levels");
    // A warm grade (golden): lifted reds, lowered blues, a little desaturation.
    let warm = write_lut(&dir, "warm.png", |[r, g, b]| {
        let l = 0.3 * r + 0.59 * g + 0.11 * b;
        let m = |x: f32| 0.8 * x + 0.2 * l;
        [(m(r) * 1.1 + 0.04).min(1.0), m(g) * 1.0, m(b) * 0.8]
    });
    hl.renderer.set_post_assets(&voxen::settings::PostAssets { lut: Some(warm), ..Default::default() }).expect("load LUT");
    let graded = hl.render(&scene, &with_lut(off), 1).expect("render");
    let warmth = |img: &image::RgbaImage| img.pixels().map(|p| p[0] as f32 - p[2] as f32).sum::<f32>() / (img.width() * img.height()) as f32;
    assert!(warmth(&graded) > warmth(&plain) + 20.0, "warm grade: {} vs {}", warmth(&graded), warmth(&plain));
    common::golden::check_effect("post_lut_warm", &graded, &plain, LUT_VISIBLE, 0.02).unwrap_or_else(|e| panic!("{e}"));
    // Bad files: a clear error naming the file, and the previous LUT stays.
    let bad = dir.join("short.png");
    image::RgbaImage::new(255, 16).save(&bad).expect("write");
    let err = hl.renderer.set_post_assets(&voxen::settings::PostAssets { lut: Some(bad.clone()), ..Default::default() }).expect_err("255x16 must fail");
    let msg = format!("{err:#}");
    assert!(msg.contains(&bad.display().to_string()) && msg.contains("255x16") && msg.contains("256x16"), "{msg}");
    assert!(err.downcast_ref::<voxen::scene::LoadError>().is_some(), "a LoadError (exit code 2)");
    let missing = dir.join("missing.png");
    let msg = format!("{:#}", hl.renderer.set_post_assets(&voxen::settings::PostAssets { lut: Some(missing.clone()), ..Default::default() }).expect_err("missing"));
    assert!(msg.contains(&missing.display().to_string()) && msg.contains("not found"), "{msg}");
    let still = hl.render(&scene, &with_lut(off), 1).expect("render");
    assert!(common::golden::flip_pair("post_lut_kept", &graded, &still).mean < 0.001, "a failed load keeps the previous LUT");
    hl.finish().expect("finish");
    drop(hl);
    common::assert_clean(&gpu);
}

/// The demo seen from where the sun (and the horizon) is in view.
fn sun_view() -> voxen::scene::Scene {
    let mut s = demo_scene();
    let dir = glam::DVec3::new(-0.796, 0.423, 0.434);
    let eye = glam::DVec3::new(4.0, 1.5, -3.0);
    s.cameras[s.active_camera] = voxen::scene::camera::Camera::look_at("sun_view", eye, eye + dir * 10.0, 90f32.to_radians());
    s
}

fn sky_off(base: RenderSettings) -> RenderSettings {
    RenderSettings { sky: voxen::settings::SkySettings { enabled: false, ..base.sky }, ..base }
}

#[test]
fn procedural_sky_has_the_sun_disc_where_the_light_comes_from() {
    let Some(gpu) = common::gpu() else { return };
    let scene = sun_view();
    let (w, h) = (160, 90);
    let mut hl = Headless::new(&gpu, w, h).expect("headless");
    // Shadow map re-rendered every frame, so pass counts compare.
    let on = RenderSettings { shadow: voxen::settings::ShadowSettings { auto_refresh: true, ..Default::default() }, ..no_fxaa() };
    hl.renderer.set_scene(&scene, &on).expect("upload");
    let sky = hl.render(&scene, &on, 1).expect("render");
    let (passes_on, bytes_on) = (hl.renderer.stats().live_passes, hl.renderer.stats().transient_bytes);
    assert!(passes(&hl).contains(&PassId::Sky));
    let flat = hl.render(&scene, &sky_off(on), 1).expect("render");
    assert!(!passes(&hl).contains(&PassId::Sky));
    // The sky pass writes in place: one pass less, no transient memory of its own.
    assert_eq!(hl.renderer.stats().live_passes, passes_on - 1);
    assert_eq!(hl.renderer.stats().transient_bytes, bytes_on);
    // The sun: a small saturated disc that the flat background does not have; elsewhere the
    // sky is the same gradient.
    let hot: Vec<(u32, u32)> = sky.enumerate_pixels().filter(|(_, _, p)| luminance(p) > 245.0).map(|(x, y, _)| (x, y)).collect();
    let flat_hot = flat.pixels().filter(|p| luminance(p) > 245.0).count();
    assert!(!hot.is_empty() && hot.len() < 60 && flat_hot == 0, "sun pixels {} (flat: {flat_hot})", hot.len());
    let (cx, cy) = (hot.iter().map(|p| p.0).sum::<u32>() / hot.len() as u32, hot.iter().map(|p| p.1).sum::<u32>() / hot.len() as u32);
    // Where the light comes from: 33 degrees above the view centre with a 90-degree fov is
    // tan(33)/tan(45) of the half height above the centre.
    let expect_y = h as f32 / 2.0 * (1.0 - 33f32.to_radians().tan());
    assert!((cx as f32 - w as f32 / 2.0).abs() < 6.0 && (cy as f32 - expect_y).abs() < 6.0, "sun at ({cx},{cy}), expected near ({}, {expect_y})", w / 2);
    let far = sky.enumerate_pixels().zip(flat.pixels()).filter(|((x, y, a), b)| a != b && (*x as i32 - cx as i32).abs().max((*y as i32 - cy as i32).abs()) > 24).count();
    assert_eq!(far, 0, "away from the sun the sky is the flat background's gradient");
    common::golden::check_effect("post_sky_sun", &sky, &flat, SUN_VISIBLE, 0.02).unwrap_or_else(|e| panic!("{e}"));
    // With bloom the sun glows.
    let bloomed = hl.render(&scene, &bloom_on(on), 1).expect("render");
    let glow = bloomed.pixels().zip(sky.pixels()).filter(|(a, b)| luminance(a) > luminance(b) + 4.0).count();
    assert!(glow > hot.len() * 4, "sun bloom: {glow} pixels brighter");
    hl.finish().expect("finish");
    drop(hl);
    common::assert_clean(&gpu);
}

#[test]
fn sky_from_equirect_and_cubemap_images_and_their_errors() {
    let Some(gpu) = common::gpu() else { return };
    let scene = sun_view();
    let dir = common::temp_dir("sky");
    let mut hl = Headless::new(&gpu, 160, 90).expect("headless");
    let s = no_fxaa();
    hl.renderer.set_scene(&scene, &s).expect("upload");
    let dominant = |p: &image::Rgba<u8>| (0..3).max_by_key(|&c| p[c]).unwrap_or(0);
    // Equirectangular: upper hemisphere red, lower green.
    let equi = dir.join("equirect.png");
    image::RgbaImage::from_fn(64, 32, |_, y| if y < 16 { image::Rgba([220, 40, 40, 255]) } else { image::Rgba([40, 220, 40, 255]) }).save(&equi).expect("write");
    hl.renderer.set_post_assets(&voxen::settings::PostAssets { sky: voxen::settings::SkySource::Equirect(equi.clone()), ..Default::default() }).expect("load sky");
    let img = hl.render(&scene, &s, 1).expect("render");
    assert!(passes(&hl).contains(&PassId::Sky));
    assert_eq!(dominant(img.get_pixel(80, 5)), 0, "upper sky from the image: {:?}", img.get_pixel(80, 5));
    assert_eq!(dominant(img.get_pixel(20, 30)), 0, "{:?}", img.get_pixel(20, 30));
    // Cubemap faces +X -X +Y -Y +Z -Z in distinct colours.
    let colors = [[255u8, 0, 0], [0, 255, 0], [0, 0, 255], [255, 255, 0], [255, 0, 255], [0, 255, 255]];
    let names = ["px", "nx", "py", "ny", "pz", "nz"];
    let faces: [std::path::PathBuf; 6] = std::array::from_fn(|i| {
        let p = dir.join(format!("{}.png", names[i]));
        let [r, g, b] = colors[i];
        image::RgbaImage::from_pixel(8, 8, image::Rgba([r, g, b, 255])).save(&p).expect("write");
        p
    });
    hl.renderer.set_post_assets(&voxen::settings::PostAssets { sky: voxen::settings::SkySource::Cubemap(faces.clone()), ..Default::default() }).expect("load sky");
    let cube = hl.render(&scene, &s, 1).expect("render");
    // The view looks along about (-0.8, 0.42, 0.43): the centre is the -X face, the top +Y.
    let (c, top) = (cube.get_pixel(80, 40), cube.get_pixel(80, 1));
    assert!(c[1] > 150 && c[0] < 100 && c[2] < 100, "centre shows -X (green): {c:?}");
    assert!(top[2] > 150 && top[0] < 100 && top[1] < 100, "top shows +Y (blue): {top:?}");
    common::golden::check("post_sky_cubemap", &cube, 0.02).unwrap_or_else(|e| panic!("{e}"));
    // Errors name the file; nothing changes on error.
    let mut bad = faces.clone();
    bad[3] = dir.join("wide.png");
    image::RgbaImage::new(8, 4).save(&bad[3]).expect("write");
    let msg = format!("{:#}", hl.renderer.set_post_assets(&voxen::settings::PostAssets { sky: voxen::settings::SkySource::Cubemap(bad.clone()), ..Default::default() }).expect_err("non-square"));
    assert!(msg.contains(&bad[3].display().to_string()) && msg.contains("square"), "{msg}");
    bad[3] = dir.join("big.png");
    image::RgbaImage::new(16, 16).save(&bad[3]).expect("write");
    let msg = format!("{:#}", hl.renderer.set_post_assets(&voxen::settings::PostAssets { sky: voxen::settings::SkySource::Cubemap(bad.clone()), ..Default::default() }).expect_err("size mismatch"));
    assert!(msg.contains(&bad[3].display().to_string()) && msg.contains("first face"), "{msg}");
    let missing = dir.join("nope.png");
    let err = hl.renderer.set_post_assets(&voxen::settings::PostAssets { sky: voxen::settings::SkySource::Equirect(missing.clone()), ..Default::default() }).expect_err("missing");
    assert!(format!("{err:#}").contains(&missing.display().to_string()) && err.downcast_ref::<voxen::scene::LoadError>().is_some(), "{err:#}");
    let again = hl.render(&scene, &s, 1).expect("render");
    assert_eq!(again.get_pixel(80, 1), top, "the cubemap stays after failed loads");
    hl.finish().expect("finish");
    drop(hl);
    common::assert_clean(&gpu);
}

#[test]
fn turning_post_effects_off_removes_their_passes_and_memory() {
    let Some(gpu) = common::gpu() else { return };
    let scene = demo_scene();
    let mut hl = Headless::new(&gpu, 96, 54).expect("headless");
    let all = RenderSettings {
        shadow: voxen::settings::ShadowSettings { auto_refresh: true, ..Default::default() },
        bloom: BloomSettings { enabled: true, ..Default::default() },
        auto_exposure: voxen::settings::AutoExposureSettings { enabled: true, ..Default::default() },
        tonemap: TonemapSettings { lut: true, ..Default::default() },
        ..Default::default()
    };
    hl.renderer.set_scene(&scene, &all).expect("upload");
    let mut run = |s: &RenderSettings| {
        hl.render(&scene, s, 1).expect("render");
        (hl.renderer.stats().live_passes, hl.renderer.stats().transient_bytes, passes(&hl))
    };
    let (n_all, b_all, names) = run(&all);
    let blur = |vertical| PassId::BloomBlur { vertical, level: 0 };
    for p in [PassId::Sky, PassId::BloomBright, blur(false), blur(true), PassId::ExposureReduce, PassId::ExposureAdapt, PassId::Tonemap] {
        assert!(names.contains(&p), "{p} in {names:?}");
    }
    // Bloom: its bright pass and 2 x passes blurs, and its half-resolution ping-pong images.
    let (n, b, names) = run(&RenderSettings { bloom: BloomSettings { enabled: false, ..all.bloom }, ..all });
    assert_eq!(n, n_all - 1 - 2 * all.bloom.passes as usize);
    assert!(!names.iter().any(|p| matches!(p, PassId::BloomBright | PassId::BloomBlur { .. })));
    let half = 48 * 27 * 8; // one RGBA16F image at half resolution
    assert!(b + 2 * half <= b_all, "bloom off frees at least two half-res images: {b} vs {b_all}");
    // Auto exposure: its two passes and the tile image.
    let (n, b, names) = run(&RenderSettings { auto_exposure: voxen::settings::AutoExposureSettings { enabled: false, ..all.auto_exposure }, ..all });
    assert_eq!(n, n_all - 2);
    assert!(!names.iter().any(|p| matches!(p, PassId::ExposureReduce | PassId::ExposureAdapt)));
    assert_eq!(b, b_all - 2 * 16, "the 2x1 RGBA32F tile image (64x64-pixel tiles)");
    // Sky: one pass; it writes in place, so no memory of its own.
    let (n, b, _) = run(&sky_off(all));
    assert_eq!((n, b), (n_all - 1, b_all));
    // The LUT is a lookup in the tonemap pass (its 16^3 texture is persistent): nothing changes.
    let (n, b, _) = run(&RenderSettings { tonemap: TonemapSettings { lut: false, ..all.tonemap }, ..all });
    assert_eq!((n, b), (n_all, b_all));
    hl.finish().expect("finish");
    drop(hl);
    common::assert_clean(&gpu);
}

#[test]
fn quality_presets_cost_more_from_low_to_ultra() {
    use voxen::settings::Quality;
    let Some(gpu) = common::gpu() else { return };
    let scene = demo_scene();
    let mut costs = Vec::new();
    for q in Quality::ALL {
        let mut s = RenderSettings::preset(q);
        // Comparable pass counts: the static shadow map is re-rendered every frame.
        s.shadow.auto_refresh = true;
        let mut hl = Headless::new(&gpu, 96, 54).expect("headless");
        hl.renderer.set_scene(&scene, &s).expect("upload");
        let img = hl.render(&scene, &s, 1).expect("render");
        assert!(img.pixels().any(|p| p[0] > 0), "{q:?} renders");
        costs.push((q, hl.renderer.stats().live_passes, hl.renderer.stats().transient_bytes, s.shadow.resolution, s.ssao.samples * s.ssao.enabled as u32));
        hl.finish().expect("finish");
    }
    eprintln!("{costs:?}");
    for w in costs.windows(2) {
        let ((qa, pa, ba, ra, sa), (qb, pb, bb, rb, sb)) = (w[0], w[1]);
        assert!(pa <= pb && ba <= bb && ra <= rb && sa <= sb, "{qa:?} {:?} must not cost more than {qb:?} {:?}", (pa, ba, ra, sa), (pb, bb, rb, sb));
    }
    let (low, ultra) = (costs[0], costs[3]);
    assert!(low.1 < ultra.1 && low.2 < ultra.2, "low {low:?} < ultra {ultra:?}");
    assert!(!RenderSettings::preset(Quality::Low).fxaa.enabled && RenderSettings::preset(Quality::Ultra).fxaa.enabled);
    common::assert_clean(&gpu);
}

#[test]
fn quality_flag_is_parsed_and_bad_values_exit_2() {
    let voxen = || std::process::Command::new(env!("CARGO_BIN_EXE_voxen"));
    for args in [&["render", "--quality", "extreme"][..], &["bench", "frame", "--quality", "best"][..], &["view", "--quality", "x"][..]] {
        let out = voxen().args(args).output().expect("run");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("unknown quality") && err.contains("low, medium, high, ultra"), "{err}");
    }
    assert_eq!(voxen::settings::Quality::parse("ultra"), Ok(voxen::settings::Quality::Ultra));
    if common::gpu().is_none() {
        return;
    }
    let out_png = common::temp_dir("quality").join("low.png");
    let out = voxen().args(["render", "--quality", "low", "--size", "64x36", "--out"]).arg(&out_png).output().expect("run");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    // Low: no SSAO, no FXAA passes.
    assert!(out_png.is_file() && !stdout.contains("ssao") && !stdout.contains("fxaa") && stdout.contains("tonemap"), "{stdout}");
    let bad_lut = common::temp_dir("quality_lut").join("missing_lut.png");
    let out = voxen().args(["render", "--size", "32x18", "--out"]).arg(common::temp_dir("q2").join("x.png")).arg("--lut").arg(&bad_lut).output().expect("run");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains(&bad_lut.display().to_string()), "{err}");
}

#[test]
fn pure_gamma_output_is_a_power_curve() {
    let Some(gpu) = common::gpu() else { return };
    let scene = demo_scene();
    let mut hl = Headless::new(&gpu, 96, 54).expect("headless");
    let srgb = no_fxaa();
    hl.renderer.set_scene(&scene, &srgb).expect("upload");
    let a = hl.render(&scene, &srgb, 1).expect("render");
    let gamma = RenderSettings { tonemap: TonemapSettings { output: voxen::settings::ToneOutput::Gamma, ..srgb.tonemap }, ..srgb };
    let b = hl.render(&scene, &gamma, 1).expect("render");
    let decode = |v: u8| {
        let c = v as f32 / 255.0;
        if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
    };
    let mut worst = 0i32;
    let mut darker_lifted = 0;
    for (p, q) in a.pixels().zip(b.pixels()) {
        for c in 0..3 {
            let expect = (decode(p[c]).powf(1.0 / 2.2) * 255.0).round() as i32;
            worst = worst.max((expect - q[c] as i32).abs());
            darker_lifted += (p[c] < 40 && q[c] > p[c]) as u32;
        }
    }
    // 8-bit sRGB input quantisation allows a couple of levels in the darks.
    assert!(worst <= 3, "pure 1/2.2 power within {worst} levels");
    assert!(darker_lifted > 0, "a pure power curve lifts the darks relative to sRGB");
    hl.finish().expect("finish");
    drop(hl);
    common::assert_clean(&gpu);
}

//! The extremes suite (issue 10 item 4) as library code, so `tests/extremes.rs` and
//! `voxen bench quality --extremes` run the same cases: each case renders under the GPU's
//! validation log and returns its measured figures against their stated tolerances.
//!
//! NaN detector: the final image is UNORM8 and Vulkan converts NaN to 0 there, so a pixel that
//! went NaN anywhere in the chain reads back exactly black. [`nan_like`] counts exactly-black
//! pixels of a case that are not exactly black in its reference (the same view without the
//! extreme): the tolerance is 0 everywhere.
#![deny(unsafe_code)]
use crate::render::headless::Headless;
use crate::scene::{Material, Mesh, Model, Node, Scene};
use crate::settings::RenderSettings;
use crate::vk::Gpu;
use glam::{DAffine3, DVec3};

pub mod hdr;
pub mod lights;
pub mod meshes;
pub mod precision;
pub mod voxels;

/// How a figure is judged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bound {
    /// measured ≤ tolerance
    AtMost(f64),
    /// measured ≥ tolerance
    AtLeast(f64),
}

/// One measured figure of one case.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub case: String,
    /// What was measured (e.g. "FLIP mean", "pixel motion px", "NaN-like pixels").
    pub metric: &'static str,
    pub measured: f64,
    pub bound: Bound,
    /// Validation errors (core + synchronization) the case added.
    pub validation: usize,
    /// A note printed after the figure (sizes, timings).
    pub note: String,
}

impl Outcome {
    pub fn new(case: impl Into<String>, metric: &'static str, measured: f64, bound: Bound) -> Self {
        Self { case: case.into(), metric, measured, bound, validation: 0, note: String::new() }
    }
    pub fn note(mut self, note: impl Into<String>) -> Self {
        self.note = note.into();
        self
    }
    pub fn passed(&self) -> bool {
        let within = match self.bound {
            Bound::AtMost(t) => self.measured <= t,
            Bound::AtLeast(t) => self.measured >= t,
        };
        within && self.validation == 0
    }
    /// One line: case, metric, measured vs tolerance, validation, verdict.
    pub fn line(&self) -> String {
        let (op, t) = match self.bound {
            Bound::AtMost(t) => ("<=", t),
            Bound::AtLeast(t) => (">=", t),
        };
        let verdict = if self.passed() { "ok" } else { "FAIL" };
        let note = if self.note.is_empty() { String::new() } else { format!("  ({})", self.note) };
        format!("{:<44} {:<28} {:>12} {op} {:<10} validation {:>2}  {verdict}{note}", self.case, self.metric, fmt(self.measured), fmt(t), self.validation)
    }
}

fn fmt(v: f64) -> String {
    if v == v.trunc() && v.abs() < 1e9 {
        format!("{v:.0}")
    } else if v.abs() >= 1e-3 {
        format!("{v:.4}")
    } else {
        format!("{v:.2e}")
    }
}

/// Options of a run. `full_1024` (the bench) also times a true 1024×1024×1024 GPU voxelization
/// where the device's per-image size limit allows it (8 GiB of volume images); the test checks
/// the limit errors and the demo at 1024 along its longest side only.
#[derive(Clone, Debug, Default)]
pub struct Options {
    pub full_1024: bool,
    /// Where to write the cases' images for review (`--save-images`).
    pub images: Option<std::path::PathBuf>,
}

impl Options {
    /// Writes `img` as `<images>/<name>.png` when images are asked for (best effort).
    pub fn save<P: image::Pixel<Subpixel = u8> + image::PixelWithColorType>(&self, name: &str, img: &image::ImageBuffer<P, Vec<u8>>) {
        if let Some(d) = &self.images {
            let _ = img.save(d.join(format!("{}.png", name.replace([' ', '/', '(', ')', '='], "_"))));
        }
    }
}

/// A named case: renders, measures, returns its figures.
pub struct Case {
    pub name: &'static str,
    pub run: fn(&Gpu, &Options) -> anyhow::Result<Vec<Outcome>>,
}

/// Every case, in the order.
pub const CASES: &[Case] = &[
    Case { name: "precision.far_from_origin", run: precision::far_from_origin },
    Case { name: "precision.sub_mm_motion", run: precision::sub_mm_motion },
    Case { name: "precision.near_plane_1e-3", run: precision::near_plane },
    Case { name: "voxels.gpu_dda_axis_grazing", run: voxels::gpu_dda_axis_and_grazing },
    Case { name: "voxels.gpu_voxelize_1024", run: voxels::voxelize_1024 },
    Case { name: "hdr.non_finite_inputs", run: hdr::non_finite_inputs },
    Case { name: "hdr.exposure_black_nan_frames", run: hdr::exposure_black_and_nan_frames },
    Case { name: "lights.many_zero_range_at_eye", run: lights::many_zero_range_and_at_eye },
    Case { name: "meshes.degenerate", run: meshes::degenerate_meshes_nodes_and_normal_maps },
    Case { name: "targets.1x1_4096x1_1x4096", run: meshes::degenerate_targets },
];

/// Cases whose name starts with `prefix` (all for "").
pub fn select(prefix: &str) -> Vec<&'static Case> {
    CASES.iter().filter(|c| c.name.starts_with(prefix)).collect()
}

/// Runs `case`, charging it the validation errors it added.
pub fn run_case(gpu: &Gpu, case: &Case, o: &Options) -> anyhow::Result<Vec<Outcome>> {
    let before = gpu.validation().error_count();
    let mut out = (case.run)(gpu, o)?;
    gpu.wait_idle()?;
    let added = gpu.validation().error_count() - before;
    for r in &mut out {
        r.validation = added;
    }
    if out.is_empty() {
        anyhow::bail!("extremes case {} measured nothing", case.name);
    }
    Ok(out)
}

pub(crate) const W: u32 = 96;
pub(crate) const H: u32 = 64;

pub(crate) fn render_at(gpu: &Gpu, scene: &Scene, s: &RenderSettings, (w, h): (u32, u32), frames: u32) -> anyhow::Result<image::RgbaImage> {
    let mut hl = Headless::new(gpu, w, h)?;
    hl.renderer.set_scene(scene, s)?;
    let img = hl.render(scene, s, frames)?;
    hl.finish()?;
    Ok(img)
}

pub(crate) fn render(gpu: &Gpu, scene: &Scene, s: &RenderSettings) -> anyhow::Result<image::RgbaImage> {
    render_at(gpu, scene, s, (W, H), 2)
}

pub(crate) fn black(p: &image::Rgba<u8>) -> bool {
    p[0] == 0 && p[1] == 0 && p[2] == 0
}

/// Pixels exactly black in `img` but not in `reference` (see the module comment).
pub fn nan_like(img: &image::RgbaImage, reference: &image::RgbaImage) -> usize {
    img.pixels().zip(reference.pixels()).filter(|(a, b)| black(a) && !black(b)).count()
}

/// Pixels whose red, green or blue differ by more than `tol` levels.
pub fn changed_pixels(a: &image::RgbaImage, b: &image::RgbaImage, tol: i32) -> usize {
    a.pixels().zip(b.pixels()).filter(|(p, q)| (0..3).any(|c| (p[c] as i32 - q[c] as i32).abs() > tol)).count()
}

/// Adds `mesh` with `material` under its own node and model at `local`; returns the node index.
pub fn add_object(s: &mut Scene, mut mesh: Mesh, material: Material, local: DAffine3) -> usize {
    s.materials.push(material);
    mesh.material = s.materials.len() - 1;
    s.meshes.push(mesh);
    s.nodes.push(Node::new("extreme", local).with_meshes(vec![s.meshes.len() - 1]));
    s.models.push(Model::new("extreme", vec![s.nodes.len() - 1]));
    s.nodes.len() - 1
}

pub fn plain(base: [f32; 4]) -> Material {
    let mut m = Material { name: "extreme".into(), base_color: base, roughness: 0.5, ..Default::default() };
    m.derive_blinn_phong();
    m
}

/// In front of the scene's camera, filling the middle of the view.
pub fn in_view(scene: &Scene) -> anyhow::Result<DVec3> {
    let c = scene.active_camera().ok_or_else(|| anyhow::anyhow!("scene has no camera"))?;
    Ok(c.position + c.forward().as_dvec3() * 3.0)
}

/// A transform that turns +Z quads to face the scene's camera, at `at`.
pub fn facing_camera(scene: &Scene, at: DVec3) -> anyhow::Result<DAffine3> {
    let c = scene.active_camera().ok_or_else(|| anyhow::anyhow!("scene has no camera"))?;
    Ok(DAffine3::from_rotation_translation(glam::DQuat::from_rotation_arc(DVec3::Z, -c.forward().as_dvec3().normalize()), at))
}

/// Marks `mask` grown by `r` pixels (Chebyshev).
pub fn dilate(mask: &[bool], w: u32, h: u32, r: i32) -> Vec<bool> {
    let mut out = vec![false; mask.len()];
    for y in 0..h as i32 {
        for x in 0..w as i32 {
            if !mask[(y * w as i32 + x) as usize] {
                continue;
            }
            for dy in -r..=r {
                for dx in -r..=r {
                    let (xx, yy) = (x + dx, y + dy);
                    if xx >= 0 && yy >= 0 && xx < w as i32 && yy < h as i32 {
                        out[(yy * w as i32 + xx) as usize] = true;
                    }
                }
            }
        }
    }
    out
}

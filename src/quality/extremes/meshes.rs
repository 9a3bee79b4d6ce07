//! Extremes: degenerate meshes (no normals/tangents/UVs, zero-area and sliver triangles), a
//! zero-scale node, a singular node matrix, zero-length normal-map texels; 1×1, 4096×1 and
//! 1×4096 render targets.
#![deny(unsafe_code)]
use super::{add_object, black, changed_pixels, facing_camera, in_view, nan_like, plain, render, render_at, Bound, Outcome};
use crate::scene::{demo_scene, primitives, Mesh, TextureData, TextureRef, Vertex};
use crate::settings::{Quality, RenderSettings};
use crate::vk::Gpu;
use glam::{DAffine3, DVec3};

pub fn degenerate_meshes_nodes_and_normal_maps(gpu: &Gpu, _: &super::Options) -> anyhow::Result<Vec<Outcome>> {
    let s = RenderSettings::default();
    let demo = demo_scene();
    let at = in_view(&demo)?;
    let reference = render(gpu, &demo, &s)?;
    let mut out = Vec::new();

    // A node with zero scale draws nothing: the image equals the demo.
    let mut zero = demo.clone();
    add_object(&mut zero, primitives::cube(1.0), plain([0.9, 0.1, 0.1, 1.0]), DAffine3::from_scale_rotation_translation(DVec3::ZERO, Default::default(), at));
    let img = render(gpu, &zero, &s)?;
    out.push(Outcome::new("zero-scale node", "changed pixels (>2/255)", changed_pixels(&img, &reference, 2) as f64, Bound::AtMost(0.0)));

    // A singular matrix (y scale 0): the cube becomes a square; its normals come from a
    // singular normal matrix and must not turn NaN.
    let mut flat = demo.clone();
    add_object(&mut flat, primitives::cube(1.0), plain([0.9, 0.1, 0.1, 1.0]), DAffine3::from_scale_rotation_translation(DVec3::new(1.0, 0.0, 1.0), Default::default(), at - DVec3::Y));
    let img = render(gpu, &flat, &s)?;
    out.push(Outcome::new("singular node matrix", "NaN-like pixels", nan_like(&img, &reference) as f64, Bound::AtMost(0.0)));

    // A mesh without normals, tangents or UVs (all zero), with degenerate triangles: zero area,
    // all three vertices equal, and a sliver.
    let mut bare = demo.clone();
    let v = |p: [f32; 3]| Vertex { position: p, normal: [0.0; 3], uv: [0.0; 2], tangent: [0.0; 4] };
    let verts = vec![v([-0.5, 0.0, 0.0]), v([0.5, 0.0, 0.0]), v([0.0, 0.8, 0.0]), v([0.2, 0.2, 0.0]), v([0.2, 0.2, 0.0]), v([0.2, 0.2, 0.0]), v([-0.5, -0.1, 0.0]), v([0.5, -0.1, 0.0]), v([0.5, -0.1 + 1e-7, 0.0])];
    let mesh = Mesh::new("bare", verts, vec![0, 1, 2, 3, 4, 5, 6, 7, 8], 0);
    add_object(&mut bare, mesh, plain([0.2, 0.8, 0.2, 1.0]), facing_camera(&demo, at)?);
    let img = render(gpu, &bare, &s)?;
    out.push(Outcome::new("mesh without normals/tangents/UVs", "NaN-like pixels", nan_like(&img, &reference) as f64, Bound::AtMost(0.0)));
    out.push(Outcome::new("mesh without normals/tangents/UVs", "changed pixels (drawn)", changed_pixels(&img, &reference, 2) as f64, Bound::AtLeast(20.0)));

    // A normal map whose texels decode to zero-length normals (128, 128, 128).
    let mut nm = demo.clone();
    nm.textures.push(Some(TextureData::from_fn("zero_normals", 4, 4, |_, _| [128, 128, 128, 255])));
    let mut m = plain([0.8, 0.8, 0.8, 1.0]);
    m.maps.normal = Some(TextureRef::new(nm.textures.len() - 1, false));
    add_object(&mut nm, primitives::plane(2.0, 2.0, 1, 1, 1.0), m, DAffine3::from_translation(at - DVec3::Y * 0.5));
    let img = render(gpu, &nm, &s)?;
    out.push(Outcome::new("zero-length normal-map texels", "NaN-like pixels", nan_like(&img, &reference) as f64, Bound::AtMost(0.0)));
    out.push(Outcome::new("zero-length normal-map texels", "changed pixels (drawn)", changed_pixels(&img, &reference, 2) as f64, Bound::AtLeast(20.0)));
    Ok(out)
}

/// The demo at the default and ultra settings into 1×1, 4096×1 and 1×4096 targets: at least
/// half the pixels lit (a NaN reads back black).
pub fn degenerate_targets(gpu: &Gpu, _: &super::Options) -> anyhow::Result<Vec<Outcome>> {
    let scene = demo_scene();
    let mut out = Vec::new();
    for (label, preset) in [("default", RenderSettings::default()), ("ultra", RenderSettings::preset(Quality::Ultra))] {
        for size in [(1, 1), (4096, 1), (1, 4096)] {
            let img = render_at(gpu, &scene, &preset, size, 1)?;
            if img.dimensions() != size {
                anyhow::bail!("{size:?}: the render came back {:?}", img.dimensions());
            }
            let black_share = img.pixels().filter(|p| black(p)).count() as f64 / img.pixels().count() as f64;
            out.push(Outcome::new(format!("{}x{} target ({label})", size.0, size.1), "black pixel share", black_share, Bound::AtMost(0.5)));
        }
    }
    Ok(out)
}

//! What the G-buffer pass stores for a hit, computed on the CPU: `gbuffer.frag` (base colour ×
//! map, alpha mask/blend, normal mapping with the interpolated tangent frame, metallic-roughness
//! → Blinn-Phong terms per pixel, specular and occlusion maps, emissive) with textures sampled
//! bilinearly from the top mip level (the reference supersamples the pixel instead of filtering
//! a mip chain). Parallax (height maps): with `parallax > 0` the uv is shifted to where the view
//! ray meets the height field (`super::parallax`, for primary rays; other rays see the flat
//! surface, as the engine's shadow, AO and GI do).
#![deny(unsafe_code)]
use super::geometry::{Hit, SceneGeometry};
use super::tonemap::srgb_to_linear;
use crate::scene::{Scene, TextureData, TextureRef, Wrap};
use glam::{Vec2, Vec3, Vec4};

/// The G-buffer contents of one sample.
#[derive(Clone, Copy, Debug)]
pub struct Surface {
    pub albedo: Vec3,
    pub spec: f32,
    pub shininess: f32,
    pub metallic: f32,
    pub roughness: f32,
    /// Material occlusion (the G-buffer's material.a).
    pub occlusion: f32,
    pub emissive: Vec3,
    /// Shading normal (facing the ray's side for double-sided materials).
    pub n: Vec3,
    /// Geometric normal on the side the ray came from (for ray offsets).
    pub ng: Vec3,
}


/// Linear float copies of the scene's textures (sRGB decoded where a material reads them so).
pub struct Textures {
    linear: Vec<Option<Vec<Vec4>>>,
    srgb: Vec<Option<Vec<Vec4>>>,
    size: Vec<(u32, u32)>,
}

impl Textures {
    pub fn new(scene: &Scene) -> Self {
        let lut: Vec<f32> = (0..256).map(|i| srgb_to_linear(i as f32 / 255.0)).collect();
        let used = |srgb: bool, i: usize| scene.materials.iter().any(|m| m.maps.iter().any(|(_, r)| r.texture == i && r.srgb == srgb));
        let conv = |t: &TextureData, srgb: bool| -> Vec<Vec4> {
            t.rgba8
                .chunks_exact(4)
                .map(|p| {
                    if srgb {
                        Vec4::new(lut[p[0] as usize], lut[p[1] as usize], lut[p[2] as usize], p[3] as f32 / 255.0)
                    } else {
                        Vec4::new(p[0] as f32, p[1] as f32, p[2] as f32, p[3] as f32) / 255.0
                    }
                })
                .collect()
        };
        let mut linear = Vec::new();
        let mut srgb = Vec::new();
        let mut size = Vec::new();
        for (i, t) in scene.textures.iter().enumerate() {
            let ok = t.as_ref().filter(|t| t.rgba8.len() as u64 == t.width as u64 * t.height as u64 * 4 && t.width > 0 && t.height > 0);
            linear.push(ok.filter(|_| used(false, i)).map(|t| conv(t, false)));
            srgb.push(ok.filter(|_| used(true, i)).map(|t| conv(t, true)));
            size.push(ok.map(|t| (t.width, t.height)).unwrap_or((0, 0)));
        }
        Self { linear, srgb, size }
    }

    /// Width and height of texture `r` ((0, 0) when it is not loaded).
    pub fn size(&self, r: &TextureRef) -> (u32, u32) {
        self.size.get(r.texture).copied().unwrap_or((0, 0))
    }

    /// Bilinear sample at `uv` (texel centres at (i + 0.5) / size) with the sampler's wrap modes;
    /// `None` when the texture is not loaded (the renderer binds a neutral default then).
    pub fn sample(&self, r: &TextureRef, uv: Vec2) -> Option<Vec4> {
        let data = if r.srgb { self.srgb.get(r.texture)?.as_ref()? } else { self.linear.get(r.texture)?.as_ref()? };
        let (w, h) = self.size[r.texture];
        let wrap = |i: i64, n: u32, mode: Wrap| -> usize {
            let n = n as i64;
            (match mode {
                Wrap::Repeat => i.rem_euclid(n),
                Wrap::ClampToEdge => i.clamp(0, n - 1),
                Wrap::MirroredRepeat => {
                    let m = i.rem_euclid(2 * n);
                    if m < n {
                        m
                    } else {
                        2 * n - 1 - m
                    }
                }
            }) as usize
        };
        if !uv.is_finite() {
            return Some(data[0]);
        }
        let x = uv.x as f64 * w as f64 - 0.5;
        let y = uv.y as f64 * h as f64 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = ((x - x0) as f32, (y - y0) as f32);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let at = |xi: i64, yi: i64| data[wrap(yi, h, r.sampler.wrap_v) * w as usize + wrap(xi, w, r.sampler.wrap_u)];
        let a = at(x0, y0).lerp(at(x0 + 1, y0), fx);
        let b = at(x0, y0 + 1).lerp(at(x0 + 1, y0 + 1), fx);
        Some(a.lerp(b, fy))
    }
}

/// Interpolated uv at a hit.
pub fn hit_uv(geo: &SceneGeometry, tri: usize, bary: Vec2) -> Vec2 {
    let a = &geo.attrs[tri];
    a.uv[0] * (1.0 - bary.x - bary.y) + a.uv[1] * bary.x + a.uv[2] * bary.y
}

/// Alpha coverage as `gbuffer.frag` decides it: MASK keeps alpha >= cutoff; BLEND (screen-door
/// dither in the engine) keeps alpha > `u`, a uniform random number, whose expectation is the
/// dither's coverage.
pub fn covered(scene: &Scene, tex: &Textures, geo: &SceneGeometry, tri: usize, bary: Vec2, u: f32) -> bool {
    let Some(m) = scene.materials.get(geo.attrs[tri].material as usize) else { return true };
    let mut a = m.base_color[3];
    if let Some(r) = &m.maps.base_color {
        if let Some(t) = tex.sample(r, hit_uv(geo, tri, bary)) {
            a *= t.w;
        }
    }
    match m.alpha_mode {
        crate::scene::AlphaMode::Opaque => true,
        crate::scene::AlphaMode::Mask { cutoff } => a >= cutoff,
        crate::scene::AlphaMode::Blend => a > u,
    }
}

/// The G-buffer values at `hit` of a ray travelling along `dir`; `parallax` is the settings'
/// parallax scale (0: off, the flat surface).
pub fn surface(scene: &Scene, tex: &Textures, geo: &SceneGeometry, hit: &Hit, dir: Vec3, use_maps: bool, parallax: f32) -> Surface {
    let a = &geo.attrs[hit.tri];
    let (b1, b2) = (hit.bary.x, hit.bary.y);
    let b0 = 1.0 - b1 - b2;
    let default = crate::scene::Material::default();
    let m = scene.materials.get(a.material as usize).unwrap_or(&default);
    let mut ng = geo.face_normal(hit.tri).normalize_or(Vec3::Y);
    if ng.dot(dir) > 0.0 {
        ng = -ng;
    }
    // gl_FrontFacing: the rasterizer's facing is the geometric one; back faces flip the normal.
    let mut n = (a.normal[0] * b0 + a.normal[1] * b1 + a.normal[2] * b2).normalize_or(ng);
    if hit.back {
        n = -n;
    }
    let mut uv = a.uv[0] * b0 + a.uv[1] * b1 + a.uv[2] * b2;
    let pscale = parallax * m.height_scale;
    if let (Some(h), true) = (&m.maps.height, use_maps && pscale > 0.0) {
        uv = super::parallax::parallax_uv(tex, h, geo, hit.tri, uv, n, -dir, pscale);
    }
    let sample = |r: &Option<TextureRef>| if use_maps { r.as_ref().and_then(|r| tex.sample(r, uv)) } else { None };
    let mut base = Vec4::from(m.base_color);
    if let Some(t) = sample(&m.maps.base_color) {
        base *= t;
    }
    if let Some(tn) = sample(&m.maps.normal) {
        let tg = a.tangent[0] * b0 + a.tangent[1] * b1 + a.tangent[2] * b2;
        let t = tg.truncate() - n * n.dot(tg.truncate());
        let tl = t.length();
        if tl > 1e-6 {
            let t = t / tl;
            let b = n.cross(t) * if tg.w < 0.0 { -1.0 } else { 1.0 };
            let mut v = tn.truncate() * 2.0 - Vec3::ONE;
            v.x *= m.normal_scale;
            v.y *= m.normal_scale;
            let mapped = t * v.x + b * v.y + n * v.z;
            let ml = mapped.length();
            if ml > 1e-6 {
                n = mapped / ml;
            }
        }
    }
    let mut metallic = m.metallic;
    let mut roughness = m.roughness;
    let mut spec = m.specular[0].max(m.specular[1]).max(m.specular[2]);
    let mut shininess = m.shininess;
    if let Some(mr) = sample(&m.maps.metallic_roughness) {
        roughness *= mr.y;
        metallic *= mr.z;
        let f0 = Vec3::splat(0.04).lerp(base.truncate(), metallic);
        spec = f0.max_element();
        let r = roughness.clamp(1e-3, 1.0);
        shininess = (2.0 / (r * r * r * r) - 2.0).clamp(1.0, 1024.0);
    }
    if let Some(s) = sample(&m.maps.specular) {
        spec *= s.x;
    }
    let mut occlusion = 1.0;
    if let Some(o) = sample(&m.maps.occlusion) {
        occlusion = 1.0 + (o.x - 1.0) * m.occlusion_strength;
    }
    let mut emissive = Vec3::from(m.emission());
    if let Some(e) = sample(&m.maps.emissive) {
        emissive *= e.truncate();
    }
    if !emissive.is_finite() {
        emissive = Vec3::ZERO;
    }
    Surface {
        albedo: base.truncate().clamp(Vec3::ZERO, Vec3::ONE),
        spec: spec.clamp(0.0, 1.0),
        // The G-buffer's decode: at least 1.
        shininess: shininess.clamp(1.0, 1024.0),
        metallic: metallic.clamp(0.0, 1.0),
        roughness: roughness.clamp(0.0, 1.0),
        occlusion: occlusion.clamp(0.0, 1.0),
        emissive,
        n,
        ng,
    }
}

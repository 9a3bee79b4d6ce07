//! CPU mirror of the image-based lighting maths in `shaders/include/ibl.glsl` and the IBL passes
//! (`passes::ibl`): cube face directions, exact texel solid angles, the 9-coefficient SH
//! projection and its irradiance (Ramamoorthi & Hanrahan 2001) and the split-sum BRDF LUT
//! (Karis 2013). Unit-tested against analytic answers; the shaders follow the same formulas.
#![deny(unsafe_code)]
use super::brdf::v_smith_ggx_correlated;
use glam::Vec3;
use std::f32::consts::PI;

/// Direction through `uv` in [0, 1]^2 of cube face `face` (+X -X +Y -Y +Z -Z), as `cube_dir`.
pub fn cube_dir(face: u32, u: f32, v: f32) -> Vec3 {
    let (x, y) = (u * 2.0 - 1.0, v * 2.0 - 1.0);
    match face {
        0 => Vec3::new(1.0, -y, -x),
        1 => Vec3::new(-1.0, -y, x),
        2 => Vec3::new(x, 1.0, y),
        3 => Vec3::new(x, -1.0, -y),
        4 => Vec3::new(x, -y, 1.0),
        _ => Vec3::new(-x, -y, -1.0),
    }
    .normalize()
}

/// Exact solid angle of texel (x, y) of a cube face `side` texels wide.
pub fn texel_solid_angle(x: u32, y: u32, side: u32) -> f32 {
    let s = side as f32;
    let (ax, ay) = (x as f32 / s * 2.0 - 1.0, y as f32 / s * 2.0 - 1.0);
    let (bx, by) = ((x + 1) as f32 / s * 2.0 - 1.0, (y + 1) as f32 / s * 2.0 - 1.0);
    let f = |x: f32, y: f32| (x * y).atan2((x * x + y * y + 1.0).sqrt());
    f(ax, ay) - f(ax, by) - f(bx, ay) + f(bx, by)
}

/// The real SH basis up to band 2 at unit `d` (the same order as `sh9_basis`).
pub fn sh9_basis(d: Vec3) -> [f32; 9] {
    [
        0.282095,
        0.488603 * d.y,
        0.488603 * d.z,
        0.488603 * d.x,
        1.092548 * d.x * d.y,
        1.092548 * d.y * d.z,
        0.315392 * (3.0 * d.z * d.z - 1.0),
        1.092548 * d.x * d.z,
        0.546274 * (d.x * d.x - d.y * d.y),
    ]
}

/// Cosine-lobe convolution factor of coefficient `i` (bands 0, 1, 2: pi, 2pi/3, pi/4).
pub fn band_factor(i: usize) -> f32 {
    match i {
        0 => PI,
        1..=3 => 2.0 * PI / 3.0,
        _ => PI / 4.0,
    }
}

/// SH coefficients of the radiance `sky` sampled at the texel centres of a cube of `side`.
pub fn project_sh(side: u32, sky: impl Fn(Vec3) -> Vec3) -> [Vec3; 9] {
    let mut sh = [Vec3::ZERO; 9];
    for face in 0..6 {
        for y in 0..side {
            for x in 0..side {
                let d = cube_dir(face, (x as f32 + 0.5) / side as f32, (y as f32 + 0.5) / side as f32);
                let c = sky(d) * texel_solid_angle(x, y, side);
                for (k, b) in sh9_basis(d).iter().enumerate() {
                    sh[k] += c * *b;
                }
            }
        }
    }
    sh
}

/// Irradiance E(n) from radiance coefficients (a Lambertian surface reflects albedo E / pi).
pub fn irradiance(sh: &[Vec3; 9], n: Vec3) -> Vec3 {
    let b = sh9_basis(n);
    sh.iter().enumerate().map(|(k, c)| *c * band_factor(k) * b[k]).sum::<Vec3>().max(Vec3::ZERO)
}

/// Hammersley point `i` of `n`.
pub fn hammersley(i: u32, n: u32) -> (f32, f32) {
    ((i as f32 + 0.5) / n as f32, i.reverse_bits() as f32 * 2.328_306_4e-10)
}

/// GGX half vector around +Z (alpha = roughness^2).
pub fn ggx_half_vector(xi: (f32, f32), a: f32) -> Vec3 {
    let phi = 2.0 * PI * xi.0;
    let cos_t = ((1.0 - xi.1) / (1.0 + (a * a - 1.0) * xi.1)).sqrt();
    let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
    Vec3::new(sin_t * phi.cos(), sin_t * phi.sin(), cos_t)
}

/// Split-sum (A, B) at `ndv`, `roughness` with `samples` GGX importance samples: the specular
/// directional albedo is F0 A + B (the texel value of `ibl_brdf_lut.comp`).
pub fn brdf_lut(ndv: f32, roughness: f32, samples: u32) -> (f32, f32) {
    let r = roughness.max(0.045);
    let a = r * r;
    let a2 = a * a;
    let v = Vec3::new((1.0 - ndv * ndv).max(0.0).sqrt(), 0.0, ndv);
    let (mut sa, mut sb) = (0.0, 0.0);
    for i in 0..samples {
        let h = ggx_half_vector(hammersley(i, samples), a);
        let l = 2.0 * v.dot(h) * h - v;
        if l.z <= 0.0 {
            continue;
        }
        let vdh = v.dot(h).max(0.0);
        let g = v_smith_ggx_correlated(ndv, l.z, a2) * 4.0 * l.z * vdh / h.z.max(1e-6);
        let fc = (1.0 - vdh).powi(5);
        sa += (1.0 - fc) * g;
        sb += fc * g;
    }
    (sa / samples as f32, sb / samples as f32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solid_angles_cover_the_sphere() {
        for side in [1, 4, 16] {
            let total: f32 = (0..side).flat_map(|y| (0..side).map(move |x| texel_solid_angle(x, y, side))).sum::<f32>() * 6.0;
            assert!((total - 4.0 * PI).abs() < 1e-3, "side {side}: {total}");
        }
    }

    #[test]
    fn cube_faces_point_along_their_axes() {
        let axes = [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z];
        for (f, a) in axes.iter().enumerate() {
            assert!(cube_dir(f as u32, 0.5, 0.5).dot(*a) > 0.9999, "face {f}");
        }
    }

    #[test]
    fn constant_sky_gives_irradiance_pi_l() {
        let l = Vec3::new(0.5, 1.0, 2.0);
        let sh = project_sh(16, |_| l);
        for n in [Vec3::X, Vec3::Y, -Vec3::Z, Vec3::new(1.0, -2.0, 0.5).normalize()] {
            let e = irradiance(&sh, n);
            assert!((e - PI * l).abs().max_element() < 1e-3 * PI * 2.0, "n {n}: {e} vs {}", PI * l);
        }
        // Only the constant band is non-zero.
        assert!(sh[1..].iter().all(|c| c.abs().max_element() < 1e-4));
    }

    #[test]
    fn upper_hemisphere_sky_gives_the_analytic_irradiance() {
        // L = 1 for d.y > 0: E(+Y) = pi, E(-Y) = 0, E(horizon) = pi / 2. Order-2 SH rings a
        // little (Ramamoorthi & Hanrahan bound its error at a few percent of pi for such a step).
        let sh = project_sh(32, |d| if d.y > 0.0 { Vec3::ONE } else { Vec3::ZERO });
        let e = |n: Vec3| irradiance(&sh, n).x;
        assert!((e(Vec3::Y) - PI).abs() < 0.1 * PI, "{}", e(Vec3::Y));
        assert!(e(-Vec3::Y) < 0.1 * PI, "{}", e(-Vec3::Y));
        assert!((e(Vec3::X) - PI / 2.0).abs() < 0.02 * PI, "{}", e(Vec3::X));
    }

    #[test]
    fn brdf_lut_matches_its_limits() {
        // Smooth, head-on: all energy reflected, none of it Fresnel's grazing part: (1, 0).
        let (a, b) = brdf_lut(1.0, 0.0, 512);
        assert!((a - 1.0).abs() < 0.02 && b.abs() < 0.01, "({a}, {b})");
        // A smooth mirror reflects everything at any angle for F0 = 1: A + B = 1.
        for ndv in [0.2, 0.5, 0.9] {
            let (a, b) = brdf_lut(ndv, 0.0, 512);
            assert!((a + b - 1.0).abs() < 0.03, "ndv {ndv}: {a} + {b}");
        }
        // Rough surfaces lose energy (single scattering) and never gain any; B grows at grazing.
        for r in [0.25, 0.5, 1.0] {
            let (a1, b1) = brdf_lut(0.9, r, 512);
            let (a2, b2) = brdf_lut(0.1, r, 512);
            assert!(a1 + b1 <= 1.001 && a2 + b2 <= 1.001, "r {r}");
            assert!(b2 > b1, "r {r}: B at grazing {b2} vs head-on {b1}");
        }
        let (a, b) = brdf_lut(0.5, 1.0, 1024);
        assert!(a + b < 0.9, "roughness 1 loses energy to multiple scattering: {}", a + b);
    }
}

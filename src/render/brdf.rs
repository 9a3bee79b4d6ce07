//! CPU mirror of `shaders/include/brdf.glsl` (Cook-Torrance metallic-roughness: GGX NDF after
//! Walter et al. 2007, height-correlated Smith visibility after Heitz 2014, Schlick Fresnel with
//! F0 = mix(0.04, albedo, metallic), kd = (1 - F(n.v))(1 - metallic), alpha = roughness^2 as in
//! Karis 2013). Used by tests to check energy conservation and finiteness at the extremes, and
//! as the reference the shader is written against (keep the two in step).
#![deny(unsafe_code)]
use glam::Vec3;
use std::f32::consts::PI;

pub const MIN_ROUGHNESS: f32 = 0.045;
pub const MIN_COS: f32 = 1e-4;

pub fn d_ggx(ndh: f32, a2: f32) -> f32 {
    let d = ndh * ndh * (a2 - 1.0) + 1.0;
    a2 / (PI * d * d).max(1e-12)
}

pub fn v_smith_ggx_correlated(ndv: f32, ndl: f32, a2: f32) -> f32 {
    let gv = ndl * (ndv * ndv * (1.0 - a2) + a2).sqrt();
    let gl = ndv * (ndl * ndl * (1.0 - a2) + a2).sqrt();
    0.5 / (gv + gl).max(1e-12)
}

pub fn f_schlick(f0: Vec3, vdh: f32) -> Vec3 {
    let f = (1.0 - vdh.clamp(0.0, 1.0)).powi(5);
    f0 + (Vec3::ONE - f0) * f
}

/// BRDF × n·l for unit vectors `n`, `v` (to the viewer), `l` (to the light).
pub fn pbr_direct(n: Vec3, v: Vec3, l: Vec3, albedo: Vec3, metallic: f32, roughness: f32) -> Vec3 {
    let ndl = n.dot(l);
    if ndl <= 0.0 {
        return Vec3::ZERO;
    }
    let ndv = n.dot(v).max(MIN_COS);
    let ndl = ndl.max(MIN_COS);
    let hv = v + l;
    let h = if hv.length() > 1e-6 { hv.normalize() } else { n };
    let ndh = n.dot(h).clamp(0.0, 1.0);
    let vdh = v.dot(h).clamp(0.0, 1.0);
    let r = roughness.clamp(MIN_ROUGHNESS, 1.0);
    let a2 = (r * r) * (r * r);
    let f0 = Vec3::splat(0.04).lerp(albedo, metallic);
    let f = f_schlick(f0, vdh);
    let spec = f * (d_ggx(ndh, a2) * v_smith_ggx_correlated(ndv, ndl, a2));
    let kd = (Vec3::ONE - f_schlick(f0, ndv)) * (1.0 - metallic);
    (kd * albedo / PI + spec) * ndl
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Directional albedo: the fraction of light from `v` reflected over the hemisphere
    /// (midpoint quadrature in theta/phi, fine enough for the narrowest lobe tested).
    fn directional_albedo(v: Vec3, albedo: Vec3, metallic: f32, roughness: f32) -> Vec3 {
        let (nt, np) = (1024, 512);
        let (dt, dp) = (0.5 * PI / nt as f32, 2.0 * PI / np as f32);
        let mut sum = Vec3::ZERO;
        for i in 0..nt {
            let t = (i as f32 + 0.5) * dt;
            let (st, ct) = t.sin_cos();
            for j in 0..np {
                let phi = (j as f32 + 0.5) * dp;
                let l = Vec3::new(st * phi.cos(), st * phi.sin(), ct);
                sum += pbr_direct(Vec3::Z, v, l, albedo, metallic, roughness) * st;
            }
        }
        sum * (dt * dp)
    }

    #[test]
    fn energy_is_conserved_for_white_materials() {
        for &r in &[0.2f32, 0.5, 1.0] {
            for &m in &[0.0f32, 1.0] {
                for &ct in &[1.0f32, 0.5, 0.1] {
                    let v = Vec3::new((1.0 - ct * ct).sqrt(), 0.0, ct);
                    let a = directional_albedo(v, Vec3::ONE, m, r);
                    assert!(a.max_element() <= 1.03, "(within the (1 - F) diffuse approximation) r {r} m {m} cos {ct}: {a}");
                    assert!(a.min_element() > 0.3, "a white surface reflects most light: r {r} m {m} cos {ct}: {a}");
                }
            }
        }
    }

    #[test]
    fn highlight_peak_falls_with_roughness() {
        let n = Vec3::Z;
        let v = Vec3::new(0.3, 0.0, 1.0).normalize();
        let l = Vec3::new(-0.3, 0.0, 1.0).normalize(); // mirror direction: the peak
        let off = Vec3::new(-0.8, 0.0, 0.6).normalize();
        let mut prev = f32::INFINITY;
        let mut prev_ratio = 0.0f32;
        for &r in &[0.05f32, 0.1, 0.2, 0.4, 0.7, 1.0] {
            let peak = pbr_direct(n, v, l, Vec3::ZERO, 0.0, r).x;
            let side = pbr_direct(n, v, off, Vec3::ZERO, 0.0, r).x;
            assert!(peak < prev, "peak falls with roughness: r {r} {peak} >= {prev}");
            assert!(side / peak > prev_ratio, "the lobe widens with roughness: r {r}");
            prev = peak;
            prev_ratio = side / peak;
        }
    }

    #[test]
    fn finite_at_roughness_zero_and_grazing_angles() {
        let n = Vec3::Z;
        let dirs = [Vec3::Z, Vec3::X, Vec3::new(1.0, 0.0, 1e-7).normalize(), Vec3::new(-1.0, 0.0, 1e-4).normalize(), Vec3::new(0.0, 1.0, 1e-3).normalize()];
        for &r in &[0.0f32, 1e-6, MIN_ROUGHNESS, 1.0] {
            for &m in &[0.0f32, 1.0] {
                for &v in &dirs {
                    for &l in &dirs {
                        let c = pbr_direct(n, v, l, Vec3::splat(0.8), m, r);
                        assert!(c.is_finite() && c.min_element() >= 0.0, "r {r} v {v} l {l}: {c}");
                    }
                    // light exactly opposite the viewer's reflection (v = -l's mirror): h degenerate
                    let c = pbr_direct(n, v, -v, Vec3::ONE, m, r);
                    assert!(c.is_finite(), "{c}");
                }
            }
        }
    }
}

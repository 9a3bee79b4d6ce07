//! Lights: directional, point (camera-relative or world-space, as the original) and spot.
#![deny(unsafe_code)]

use glam::{DVec3, Vec3};

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightKind {
    /// `direction` is the direction the light travels (from the light towards the scene).
    Directional { direction: Vec3 },
    /// `camera_relative`: `position` is an offset from the camera in use (the original's
    /// "Point"); otherwise a world position (the original's "Point WS").
    Point { position: DVec3, camera_relative: bool },
    /// Cone angles are half-angles in radians, `inner_cone <= outer_cone`.
    Spot { position: DVec3, direction: Vec3, inner_cone: f32, outer_cone: f32 },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Light {
    pub name: String,
    pub kind: LightKind,
    pub ambient: Vec3,
    pub diffuse: Vec3,
    pub specular: Vec3,
    pub intensity: f32,
    /// Attenuation = 1 / (1 + linear·d + quadratic·d²).
    pub linear: f32,
    pub quadratic: f32,
    pub casts_shadow: bool,
    pub enabled: bool,
}

fn safe_dir(d: Vec3) -> Vec3 {
    let n = d.normalize_or_zero();
    if n == Vec3::ZERO {
        Vec3::NEG_Y
    } else {
        n
    }
}

impl Light {
    fn with_kind(name: impl Into<String>, kind: LightKind, color: Vec3, intensity: f32) -> Self {
        Self {
            name: name.into(),
            kind,
            ambient: color * 0.05,
            diffuse: color,
            specular: color,
            intensity,
            linear: 0.09,
            quadratic: 0.032,
            casts_shadow: false,
            enabled: true,
        }
    }

    /// A sun-like light travelling along `direction` (normalised; zero → straight down).
    pub fn directional(name: impl Into<String>, direction: Vec3, color: Vec3, intensity: f32) -> Self {
        let mut l = Self::with_kind(name, LightKind::Directional { direction: safe_dir(direction) }, color, intensity);
        l.linear = 0.0;
        l.quadratic = 0.0;
        l
    }

    /// A world-space point light (the original's "Point WS").
    pub fn point(name: impl Into<String>, position: DVec3, color: Vec3, intensity: f32) -> Self {
        Self::with_kind(name, LightKind::Point { position, camera_relative: false }, color, intensity)
    }

    /// A point light that follows the camera in use (the original's plain "Point").
    pub fn point_camera_relative(name: impl Into<String>, offset: DVec3, color: Vec3, intensity: f32) -> Self {
        Self::with_kind(name, LightKind::Point { position: offset, camera_relative: true }, color, intensity)
    }

    /// A spot light; cone half-angles in radians (sorted and clamped to [0, π/2)).
    pub fn spot(
        name: impl Into<String>,
        position: DVec3,
        direction: Vec3,
        inner_cone: f32,
        outer_cone: f32,
        color: Vec3,
        intensity: f32,
    ) -> Self {
        let lim = std::f32::consts::FRAC_PI_2 - 1e-3;
        let fix = |a: f32| if a.is_finite() { a.clamp(0.0, lim) } else { 0.5 };
        let (i, o) = (fix(inner_cone), fix(outer_cone));
        let kind = LightKind::Spot { position, direction: safe_dir(direction), inner_cone: i.min(o), outer_cone: i.max(o) };
        Self::with_kind(name, kind, color, intensity)
    }

    /// World position for point/spot lights; `None` for directional ones.
    pub fn world_position(&self, camera_pos: DVec3) -> Option<DVec3> {
        match self.kind {
            LightKind::Directional { .. } => None,
            LightKind::Point { position, camera_relative: true } => Some(camera_pos + position),
            LightKind::Point { position, camera_relative: false } => Some(position),
            LightKind::Spot { position, .. } => Some(position),
        }
    }

    /// Travel direction for directional and spot lights.
    pub fn direction(&self) -> Option<Vec3> {
        match self.kind {
            LightKind::Directional { direction } | LightKind::Spot { direction, .. } => Some(direction),
            LightKind::Point { .. } => None,
        }
    }

    /// 1 / (1 + linear·d + quadratic·d²); 1 for directional lights.
    pub fn attenuation(&self, d: f32) -> f32 {
        if matches!(self.kind, LightKind::Directional { .. }) {
            return 1.0;
        }
        let d = d.max(0.0);
        let a = 1.0 / (1.0 + self.linear.max(0.0) * d + self.quadratic.max(0.0) * d * d);
        if a.is_finite() {
            a
        } else {
            0.0
        }
    }

    /// Distance beyond which `intensity · max(diffuse) · attenuation(d) < threshold`
    /// (a culling radius). Infinite for directional lights or lights without falloff.
    pub fn range(&self, threshold: f32) -> f32 {
        if matches!(self.kind, LightKind::Directional { .. }) {
            return f32::INFINITY;
        }
        let peak = self.intensity.max(0.0) * self.diffuse.max_element().max(0.0);
        if !(threshold > 0.0) {
            return f32::INFINITY;
        }
        // attenuation needed to fall below the threshold
        let t = threshold / peak;
        if !(t < 1.0) {
            return 0.0;
        }
        let (l, q) = (self.linear.max(0.0) as f64, self.quadratic.max(0.0) as f64);
        let c = 1.0 - 1.0 / t as f64; // < 0
        // The positive root of q r² + l r + c = 0 in the form without cancellation,
        // 2(-c) / (l + sqrt(l² - 4qc)), in f64: with l, q ~ 1e30 the textbook form overflowed
        // to an infinite range (a light that lights nothing was put in every tile).
        let r = if q > 0.0 || l > 0.0 { 2.0 * -c / (l + (l * l - 4.0 * q * c).sqrt()) } else { f64::INFINITY };
        if r.is_nan() {
            f32::INFINITY
        } else {
            r as f32
        }
    }

    /// Spot cone falloff for the angle between the spot axis and the direction to a point:
    /// 1 inside the inner cone, 0 outside the outer cone, smooth in between. 1 for other kinds.
    pub fn cone_factor(&self, cos_angle: f32) -> f32 {
        match self.kind {
            LightKind::Spot { inner_cone, outer_cone, .. } => {
                let (ci, co) = (inner_cone.cos(), outer_cone.cos());
                if ci - co <= 1e-6 {
                    return if cos_angle >= co { 1.0 } else { 0.0 };
                }
                let x = ((cos_angle - co) / (ci - co)).clamp(0.0, 1.0);
                x * x * (3.0 - 2.0 * x)
            }
            _ => 1.0,
        }
    }
}

/// The light cutoff (`LightCullingSettings::cutoff`) that `scatter_point_lights` is meant for:
/// with a purely quadratic falloff the radiance at distance d is about cutoff·R²/(π d²), so
/// lights that are bright near their position and short-ranged need a cutoff well above the
/// default 1/256.
pub const SCATTER_CUTOFF: f32 = 1.0 / 32.0;

/// `n` coloured world-space point lights scattered deterministically (fixed hash sequence)
/// over `bounds`: uniform in x/z, in the lower 3-15 % of the height, each with a purely
/// quadratic falloff whose range (where `light_range` with `cutoff` ends it) is
/// 2.5 × the mean spacing `max(x/z extent) / √n` (at least 0.5), so the lit fraction of the
/// floor stays about constant as `n` grows. For the many-lights tests and `voxen bench frame --lights N`.
pub fn scatter_point_lights(bounds: &crate::scene::Aabb, n: usize, cutoff: f32) -> Vec<Light> {
    if n == 0 || bounds.is_empty() || cutoff.is_nan() || cutoff <= 0.0 {
        return Vec::new();
    }
    let (min, max) = (bounds.min, bounds.max);
    let size = max - min;
    let radius = (2.5 * size.x.max(size.z) / (n as f64).sqrt()).max(0.5) as f32;
    let intensity = 4.0f32;
    // light_range's peak for a unit colour: intensity × π.
    let peak = intensity * std::f32::consts::PI;
    let quadratic = (peak / cutoff - 1.0).max(0.0) / (radius * radius);
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|i| {
            let p = DVec3::new(min.x + next() * size.x, min.y + (0.03 + 0.12 * next()) * size.y, min.z + next() * size.z);
            let hue = next() as f32 * 6.0;
            let c = Vec3::new((hue - 3.0).abs() - 1.0, 2.0 - (hue - 2.0).abs(), 2.0 - (hue - 4.0).abs()).clamp(Vec3::ZERO, Vec3::ONE);
            let mut l = Light::point(format!("scattered_{i}"), p, c * 0.8 + Vec3::splat(0.2), intensity);
            l.ambient = Vec3::ZERO;
            l.linear = 0.0;
            l.quadratic = quadratic;
            l
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn positions_attenuation_range() {
        let cam = DVec3::new(10.0, 0.0, 0.0);
        let p = Light::point("p", DVec3::Y, Vec3::ONE, 1.0);
        assert_eq!(p.world_position(cam), Some(DVec3::Y));
        let r = Light::point_camera_relative("r", DVec3::Y, Vec3::ONE, 1.0);
        assert_eq!(r.world_position(cam), Some(DVec3::new(10.0, 1.0, 0.0)));
        let d = Light::directional("d", Vec3::ZERO, Vec3::ONE, 1.0);
        assert_eq!(d.world_position(cam), None);
        assert_eq!(d.direction(), Some(Vec3::NEG_Y));
        assert_eq!(p.attenuation(0.0), 1.0);
        let range = p.range(0.01);
        assert!((p.attenuation(range) - 0.01).abs() < 1e-4, "{range}");
        assert_eq!(d.range(0.01), f32::INFINITY);
        let mut lin = p.clone();
        lin.quadratic = 0.0;
        assert!((lin.attenuation(lin.range(0.1)) - 0.1).abs() < 1e-5);
        // Extreme falloffs: finite, tiny ranges (the textbook root overflowed to infinity).
        let mut steep = p.clone();
        (steep.linear, steep.quadratic) = (1e30, 1e30);
        let r = steep.range(0.01);
        assert!(r.is_finite() && r < 1e-27, "{r}");
        let mut gentle = p.clone();
        (gentle.linear, gentle.quadratic) = (0.0, 1e-30);
        let r = gentle.range(0.01);
        assert!(r.is_finite() && (gentle.attenuation(r) - 0.01).abs() < 1e-3, "{r}");
        let s = Light::spot("s", DVec3::ZERO, Vec3::NEG_Y, 0.5, 0.3, Vec3::ONE, 1.0);
        assert!(matches!(s.kind, LightKind::Spot { inner_cone, outer_cone, .. } if inner_cone == 0.3 && outer_cone == 0.5));
        assert_eq!(s.cone_factor(1.0), 1.0);
        assert_eq!(s.cone_factor(0.0), 0.0);
    }
}

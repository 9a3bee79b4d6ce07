//! Normals for point clouds that have none (a range scan such as the Stanford bunny): the
//! direction of least variance of each point's neighbours within a radius (principal component
//! analysis of the local covariance, Hoppe et al. 1992, "Surface reconstruction from
//! unorganized points", SIGGRAPH). The sign is left open: the splat shader turns every normal
//! towards the camera.
#![deny(unsafe_code)]
use std::collections::HashMap;

use glam::{DMat3, DVec3, Vec3};

/// Fewest neighbours (the point included) that define a plane well enough.
const MIN_NEIGHBOURS: usize = 5;

/// One unit normal per point from the neighbours within `radius`; `Vec3::ZERO` where fewer than
/// [`MIN_NEIGHBOURS`] points are that close (the splat's own sphere normal then shades it).
pub fn estimate_normals(positions: &[Vec3], radius: f32) -> Vec<Vec3> {
    if radius.is_nan() || radius <= 0.0 || radius.is_infinite() {
        return vec![Vec3::ZERO; positions.len()];
    }
    let cell = |p: Vec3| -> (i32, i32, i32) {
        let q = (p / radius).floor();
        (q.x as i32, q.y as i32, q.z as i32)
    };
    let mut grid: HashMap<(i32, i32, i32), Vec<u32>> = HashMap::new();
    for (i, &p) in positions.iter().enumerate() {
        grid.entry(cell(p)).or_default().push(i as u32);
    }
    let r2 = radius * radius;
    let mut near: Vec<Vec3> = Vec::new();
    positions
        .iter()
        .map(|&p| {
            near.clear();
            let c = cell(p);
            for dz in -1..=1 {
                for dy in -1..=1 {
                    for dx in -1..=1 {
                        let Some(list) = grid.get(&(c.0 + dx, c.1 + dy, c.2 + dz)) else { continue };
                        near.extend(list.iter().map(|&j| positions[j as usize]).filter(|q| q.distance_squared(p) <= r2));
                    }
                }
            }
            if near.len() < MIN_NEIGHBOURS {
                return Vec3::ZERO;
            }
            least_variance_direction(&near).map(|n| n.as_vec3()).unwrap_or(Vec3::ZERO)
        })
        .collect()
}

/// The unit eigenvector of the smallest eigenvalue of the points' covariance, by power
/// iteration on `trace(C) I - C` (its largest eigenvector); `None` for a degenerate set.
pub fn least_variance_direction(points: &[Vec3]) -> Option<DVec3> {
    let n = points.len() as f64;
    let mean = points.iter().fold(DVec3::ZERO, |a, p| a + p.as_dvec3()) / n;
    let mut c = DMat3::ZERO;
    for p in points {
        let d = p.as_dvec3() - mean;
        c += DMat3::from_cols(d * d.x, d * d.y, d * d.z);
    }
    let trace = c.x_axis.x + c.y_axis.y + c.z_axis.z;
    if trace.is_nan() || trace <= 0.0 {
        return None;
    }
    let m = DMat3::from_diagonal(DVec3::splat(trace)) - c;
    // start from m's longest column: it has a component along the top eigenvector unless m is 0
    let mut v = [m.x_axis, m.y_axis, m.z_axis].into_iter().max_by(|a, b| a.length_squared().total_cmp(&b.length_squared()))?;
    for _ in 0..48 {
        v = (m * v).try_normalize()?;
    }
    Some(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tilted_plane_gets_its_normal_and_isolated_points_none() {
        let n = Vec3::new(1.0, 2.0, 2.0).normalize();
        let (u, w) = n.any_orthonormal_pair();
        let mut pts: Vec<Vec3> = (0..20).flat_map(|i| (0..20).map(move |j| (i as f32, j as f32))).map(|(i, j)| u * i * 0.1 + w * j * 0.1).collect();
        pts.push(Vec3::splat(100.0));
        let normals = estimate_normals(&pts, 0.25);
        for k in [0, 41, 210, 399] {
            assert!(normals[k].dot(n).abs() > 0.999, "{k}: {:?}", normals[k]);
        }
        assert_eq!(normals[400], Vec3::ZERO, "an isolated point has no normal");
        assert!(least_variance_direction(&[Vec3::ONE; 4]).is_none());
    }
}

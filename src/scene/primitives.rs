//! Mesh factory (the original's MeshFactory): quad, plane, cube, sphere, triangle. Every mesh has
//! normals, UVs (glTF convention: v grows downwards in the image) and tangents; faces are CCW
//! seen from outside. The material index is 0: set `mesh.material` afterwards.
#![deny(unsafe_code)]

use glam::Vec3;

use super::mesh::{generate_tangents, Mesh, Vertex};

fn finish(name: &str, mut vertices: Vec<Vertex>, indices: Vec<u32>) -> Mesh {
    generate_tangents(&mut vertices, &indices);
    Mesh::new(name, vertices, indices, 0)
}

/// Appends a `w × h` face centred at `c`, spanned by unit axes `u`, `v` (normal = u × v),
/// with UVs `(0..uv_scale)` along `u` and along −`v`.
fn push_face(vs: &mut Vec<Vertex>, is: &mut Vec<u32>, c: Vec3, u: Vec3, v: Vec3, w: f32, h: f32, uv_scale: [f32; 2]) {
    let n = u.cross(v).normalize_or_zero();
    let base = vs.len() as u32;
    for (i, j) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
        let p = c + u * (w * (i - 0.5)) + v * (h * (j - 0.5));
        vs.push(Vertex::new(p.to_array(), n.to_array(), [i * uv_scale[0], (1.0 - j) * uv_scale[1]]));
    }
    is.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
}

/// A `width × height` quad in the XY plane facing +Z.
pub fn quad(width: f32, height: f32) -> Mesh {
    let (mut vs, mut is) = (Vec::new(), Vec::new());
    push_face(&mut vs, &mut is, Vec3::ZERO, Vec3::X, Vec3::Y, width, height, [1.0, 1.0]);
    finish("quad", vs, is)
}

/// One triangle in the XY plane facing +Z.
pub fn triangle(size: f32) -> Mesh {
    let h = size * 0.5;
    let vs = vec![
        Vertex::new([-h, -h, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0]),
        Vertex::new([h, -h, 0.0], [0.0, 0.0, 1.0], [1.0, 1.0]),
        Vertex::new([0.0, h, 0.0], [0.0, 0.0, 1.0], [0.5, 0.0]),
    ];
    finish("triangle", vs, vec![0, 1, 2])
}

/// A `size_x × size_z` plane in the XZ plane (y = 0) facing +Y, centred at the origin, with
/// `subdiv_x × subdiv_z` cells (at least 1) and UVs `0..uv_scale` (texture tiling).
pub fn plane(size_x: f32, size_z: f32, subdiv_x: u32, subdiv_z: u32, uv_scale: f32) -> Mesh {
    let (nx, nz) = (subdiv_x.clamp(1, 1024), subdiv_z.clamp(1, 1024));
    let mut vs = Vec::with_capacity(((nx + 1) * (nz + 1)) as usize);
    for j in 0..=nz {
        for i in 0..=nx {
            let (fx, fz) = (i as f32 / nx as f32, j as f32 / nz as f32);
            vs.push(Vertex::new(
                [size_x * (fx - 0.5), 0.0, size_z * (fz - 0.5)],
                [0.0, 1.0, 0.0],
                [fx * uv_scale, fz * uv_scale],
            ));
        }
    }
    let mut is = Vec::with_capacity((nx * nz * 6) as usize);
    let idx = |i: u32, j: u32| j * (nx + 1) + i;
    for j in 0..nz {
        for i in 0..nx {
            let (a, b, c, d) = (idx(i, j), idx(i + 1, j), idx(i, j + 1), idx(i + 1, j + 1));
            is.extend_from_slice(&[a, c, b, b, c, d]);
        }
    }
    finish("plane", vs, is)
}

/// An axis-aligned cube of edge `size` centred at the origin: 24 vertices, each face with its
/// own full 0..1 UV square.
pub fn cube(size: f32) -> Mesh {
    let (mut vs, mut is) = (Vec::with_capacity(24), Vec::with_capacity(36));
    let h = size * 0.5;
    let faces = [
        (Vec3::X, Vec3::NEG_Z, Vec3::Y),
        (Vec3::NEG_X, Vec3::Z, Vec3::Y),
        (Vec3::Y, Vec3::X, Vec3::NEG_Z),
        (Vec3::NEG_Y, Vec3::X, Vec3::Z),
        (Vec3::Z, Vec3::X, Vec3::Y),
        (Vec3::NEG_Z, Vec3::NEG_X, Vec3::Y),
    ];
    for (n, u, v) in faces {
        push_face(&mut vs, &mut is, n * h, u, v, size, size, [1.0, 1.0]);
    }
    finish("cube", vs, is)
}

/// A UV sphere: `segments` around (≥ 3), `rings` from pole to pole (≥ 2); the seam is duplicated.
pub fn sphere(radius: f32, segments: u32, rings: u32) -> Mesh {
    let (ns, nr) = (segments.clamp(3, 1024), rings.clamp(2, 1024));
    let mut vs = Vec::with_capacity(((ns + 1) * (nr + 1)) as usize);
    for r in 0..=nr {
        let theta = std::f32::consts::PI * r as f32 / nr as f32;
        for s in 0..=ns {
            let phi = std::f32::consts::TAU * s as f32 / ns as f32;
            let n = Vec3::new(theta.sin() * phi.sin(), theta.cos(), theta.sin() * phi.cos());
            vs.push(Vertex::new((n * radius).to_array(), n.to_array(), [s as f32 / ns as f32, r as f32 / nr as f32]));
        }
    }
    let idx = |r: u32, s: u32| r * (ns + 1) + s;
    let mut is = Vec::new();
    for r in 0..nr {
        for s in 0..ns {
            let (a, b, c, d) = (idx(r, s), idx(r + 1, s), idx(r, s + 1), idx(r + 1, s + 1));
            if r != 0 {
                is.extend_from_slice(&[a, b, c]);
            }
            if r != nr - 1 {
                is.extend_from_slice(&[c, b, d]);
            }
        }
    }
    finish("sphere", vs, is)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(m: &Mesh) {
        m.validate().unwrap();
        for t in m.indices.chunks(3) {
            let p = |i: u32| Vec3::from(m.vertices[i as usize].position);
            let face = (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0]));
            let n = Vec3::from(m.vertices[t[0] as usize].normal) + Vec3::from(m.vertices[t[1] as usize].normal);
            assert!(face.dot(n) > 0.0, "{}: triangle {t:?} is not CCW from outside", m.name);
        }
        for v in &m.vertices {
            let n = Vec3::from(v.normal);
            let t = Vec3::from_slice(&v.tangent[..3]);
            assert!((n.length() - 1.0).abs() < 1e-4 && (t.length() - 1.0).abs() < 1e-4 && n.dot(t).abs() < 1e-4);
        }
        assert!(!m.bounds.is_empty());
    }

    #[test]
    fn primitives_are_valid() {
        let c = cube(2.0);
        assert_eq!((c.vertices.len(), c.indices.len()), (24, 36));
        assert_eq!(c.bounds.max, glam::DVec3::ONE);
        check(&c);
        let p = plane(20.0, 10.0, 4, 2, 5.0);
        assert_eq!((p.vertices.len(), p.triangle_count()), (15, 16));
        check(&p);
        check(&quad(1.0, 2.0));
        check(&triangle(1.0));
        let s = sphere(1.0, 16, 8);
        assert_eq!(s.triangle_count(), 16 * 8 * 2 - 2 * 16);
        check(&s);
        // tangent follows +u on the plane and cube +Z face
        assert!((Vec3::from_slice(&p.vertices[0].tangent[..3]) - Vec3::X).length() < 1e-5);
    }
}

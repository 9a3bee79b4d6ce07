//! CPU-side triangle meshes: the vertex layout shared with the renderer, local bounds and
//! normal/tangent generation.
#![deny(unsafe_code)]

use glam::{DMat4, DVec3, Vec2, Vec3};

/// One vertex as uploaded to the GPU (48 bytes, no padding).
/// `tangent.w` is the bitangent sign, glTF convention: `bitangent = cross(normal, tangent.xyz) *
/// tangent.w` points towards decreasing v (image up), matching glTF normal maps (green = up).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub uv: [f32; 2],
    pub tangent: [f32; 4],
}

const _: () = assert!(std::mem::size_of::<Vertex>() == 48);

impl Vertex {
    pub fn new(position: [f32; 3], normal: [f32; 3], uv: [f32; 2]) -> Self {
        Self { position, normal, uv, tangent: [1.0, 0.0, 0.0, 1.0] }
    }
}

/// Axis-aligned bounding box in f64. The empty box has `min = +inf`, `max = -inf`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    pub min: DVec3,
    pub max: DVec3,
}

impl Default for Aabb {
    fn default() -> Self {
        Self::empty()
    }
}

impl Aabb {
    pub const fn empty() -> Self {
        Self { min: DVec3::splat(f64::INFINITY), max: DVec3::splat(f64::NEG_INFINITY) }
    }

    pub fn new(min: DVec3, max: DVec3) -> Self {
        Self { min: min.min(max), max: min.max(max) }
    }

    pub fn from_points<I: IntoIterator<Item = DVec3>>(points: I) -> Self {
        let mut b = Self::empty();
        for p in points {
            b.extend(p);
        }
        b
    }

    pub fn is_empty(&self) -> bool {
        !(self.min.x <= self.max.x && self.min.y <= self.max.y && self.min.z <= self.max.z)
    }

    /// Grows the box to contain `p`. Non-finite points are ignored.
    pub fn extend(&mut self, p: DVec3) {
        if !p.is_finite() {
            return;
        }
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }

    pub fn union(&self, other: &Aabb) -> Aabb {
        if self.is_empty() {
            return *other;
        }
        if other.is_empty() {
            return *self;
        }
        Aabb { min: self.min.min(other.min), max: self.max.max(other.max) }
    }

    /// Bounds of the 8 transformed corners.
    pub fn transformed(&self, m: &DMat4) -> Aabb {
        if self.is_empty() {
            return *self;
        }
        let mut out = Aabb::empty();
        for i in 0..8 {
            let c = DVec3::new(
                if i & 1 == 0 { self.min.x } else { self.max.x },
                if i & 2 == 0 { self.min.y } else { self.max.y },
                if i & 4 == 0 { self.min.z } else { self.max.z },
            );
            out.extend(m.transform_point3(c));
        }
        out
    }

    pub fn center(&self) -> DVec3 {
        if self.is_empty() {
            DVec3::ZERO
        } else {
            (self.min + self.max) * 0.5
        }
    }

    /// Full size (max - min); zero for an empty box.
    pub fn extent(&self) -> DVec3 {
        if self.is_empty() {
            DVec3::ZERO
        } else {
            self.max - self.min
        }
    }

    /// Radius of the bounding sphere around `center()`.
    pub fn radius(&self) -> f64 {
        self.extent().length() * 0.5
    }

    pub fn contains(&self, p: DVec3) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }
}

/// One triangle list with one material. Indices are always u32 triangle lists.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    pub name: String,
    pub vertices: Vec<Vertex>,
    pub indices: Vec<u32>,
    /// Index into `Scene::materials`.
    pub material: usize,
    /// Local-space bounds of the vertices.
    pub bounds: Aabb,
}

impl Mesh {
    /// Builds a mesh and computes its bounds.
    pub fn new(name: impl Into<String>, vertices: Vec<Vertex>, indices: Vec<u32>, material: usize) -> Self {
        let mut m = Mesh { name: name.into(), vertices, indices, material, bounds: Aabb::empty() };
        m.compute_bounds();
        m
    }

    pub fn compute_bounds(&mut self) {
        self.bounds = Aabb::from_points(self.vertices.iter().map(|v| Vec3::from(v.position).as_dvec3()));
    }

    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Checks the invariants the renderer relies on: a whole number of triangles, every index in range.
    pub fn validate(&self) -> Result<(), String> {
        if self.indices.len() % 3 != 0 {
            return Err(format!("mesh '{}': {} indices is not a whole number of triangles", self.name, self.indices.len()));
        }
        let n = self.vertices.len();
        if let Some((i, v)) = self.indices.iter().enumerate().find(|(_, &v)| v as usize >= n) {
            return Err(format!("mesh '{}': index #{i} = {v} is out of range (vertex count {n})", self.name));
        }
        Ok(())
    }
}

fn safe_normalize(v: Vec3, fallback: Vec3) -> Vec3 {
    let l = v.length();
    if l.is_finite() && l > 1e-20 {
        v / l
    } else {
        fallback
    }
}

fn triangles(indices: &[u32], n: usize) -> impl Iterator<Item = [usize; 3]> + '_ {
    indices
        .chunks_exact(3)
        .map(|t| [t[0] as usize, t[1] as usize, t[2] as usize])
        .filter(move |t| t.iter().all(|&i| i < n))
}

/// Per-triangle UV-derivative tangents accumulated per vertex, Gram-Schmidt orthogonalised
/// against the vertex normal, handedness in `w` (±1). Where UVs are degenerate the tangent is any
/// unit vector orthogonal to the normal. Never produces NaN. Out-of-range indices are skipped.
pub fn generate_tangents(vertices: &mut [Vertex], indices: &[u32]) {
    let n = vertices.len();
    let mut tan = vec![Vec3::ZERO; n];
    let mut bit = vec![Vec3::ZERO; n];
    for [a, b, c] in triangles(indices, n) {
        let (p0, p1, p2) = (
            Vec3::from(vertices[a].position),
            Vec3::from(vertices[b].position),
            Vec3::from(vertices[c].position),
        );
        let (t0, t1, t2) = (Vec2::from(vertices[a].uv), Vec2::from(vertices[b].uv), Vec2::from(vertices[c].uv));
        let (e1, e2) = (p1 - p0, p2 - p0);
        let (d1, d2) = (t1 - t0, t2 - t0);
        let det = d1.x * d2.y - d2.x * d1.y;
        if !det.is_finite() || det.abs() < 1e-20 {
            continue;
        }
        let r = 1.0 / det;
        let t = (e1 * d2.y - e2 * d1.y) * r;
        let bt = (e2 * d1.x - e1 * d2.x) * r;
        if !t.is_finite() || !bt.is_finite() {
            continue;
        }
        for i in [a, b, c] {
            tan[i] += t;
            bit[i] += bt;
        }
    }
    for (i, v) in vertices.iter_mut().enumerate() {
        let nrm = safe_normalize(Vec3::from(v.normal), Vec3::Y);
        let t = tan[i] - nrm * nrm.dot(tan[i]);
        let t = safe_normalize(t, nrm.any_orthonormal_vector());
        // glTF convention: cross(n, t) * w points to image-up (decreasing v), so the sign
        // compares against -dP/dv
        let w = if nrm.cross(t).dot(bit[i]) > 0.0 { -1.0 } else { 1.0 };
        v.tangent = [t.x, t.y, t.z, w];
    }
}

/// Area-weighted smooth normals (shared vertices keep sharing). Vertices touched by no
/// non-degenerate triangle get +Y.
pub fn generate_smooth_normals(vertices: &mut [Vertex], indices: &[u32]) {
    let n = vertices.len();
    let mut acc = vec![Vec3::ZERO; n];
    for [a, b, c] in triangles(indices, n) {
        let p0 = Vec3::from(vertices[a].position);
        let fn_ = (Vec3::from(vertices[b].position) - p0).cross(Vec3::from(vertices[c].position) - p0);
        if fn_.is_finite() {
            for i in [a, b, c] {
                acc[i] += fn_;
            }
        }
    }
    for (v, a) in vertices.iter_mut().zip(acc) {
        v.normal = safe_normalize(a, Vec3::Y).to_array();
    }
}

/// Flat normals: every triangle gets its own three vertices carrying the face normal
/// (as glTF requires when normals are absent). Out-of-range triangles are dropped.
pub fn generate_flat_normals(vertices: &[Vertex], indices: &[u32]) -> (Vec<Vertex>, Vec<u32>) {
    let n = vertices.len();
    let mut out_v = Vec::with_capacity(indices.len());
    for [a, b, c] in triangles(indices, n) {
        let p0 = Vec3::from(vertices[a].position);
        let fnrm = (Vec3::from(vertices[b].position) - p0).cross(Vec3::from(vertices[c].position) - p0);
        let fnrm = safe_normalize(fnrm, Vec3::Y).to_array();
        for i in [a, b, c] {
            let mut v = vertices[i];
            v.normal = fnrm;
            out_v.push(v);
        }
    }
    let out_i = (0..out_v.len() as u32).collect();
    (out_v, out_i)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_tangents(vs: &[Vertex]) {
        for v in vs {
            let t = Vec3::from_slice(&v.tangent[..3]);
            let n = Vec3::from(v.normal).normalize_or(Vec3::Y);
            assert!(v.tangent.iter().all(|x| x.is_finite()), "{v:?}");
            assert!((t.length() - 1.0).abs() < 1e-4, "{v:?}");
            assert!(t.dot(n).abs() < 1e-4, "{v:?}");
            assert!(v.tangent[3] == 1.0 || v.tangent[3] == -1.0);
        }
    }

    #[test]
    fn tangents_follow_u_and_handedness() {
        let mut vs = vec![
            Vertex::new([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0]),
            Vertex::new([1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0]),
            Vertex::new([0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0]),
        ];
        // v grows with +y: image-up is -y, so this mapping is mirrored in glTF terms
        generate_tangents(&mut vs, &[0, 1, 2]);
        check_tangents(&vs);
        assert!((Vec3::from_slice(&vs[0].tangent[..3]) - Vec3::X).length() < 1e-5);
        assert_eq!(vs[0].tangent[3], -1.0);
        // standard glTF mapping (v = 1 - y) → positive handedness
        for v in &mut vs {
            v.uv[1] = -v.uv[1];
        }
        generate_tangents(&mut vs, &[0, 1, 2]);
        check_tangents(&vs);
        assert_eq!(vs[0].tangent[3], 1.0);
    }

    #[test]
    fn tangents_never_nan_on_degenerate_input() {
        let mut vs = vec![
            Vertex::new([0.0; 3], [0.0, 1.0, 0.0], [0.5, 0.5]),
            Vertex::new([0.0; 3], [0.0, 0.0, 0.0], [0.5, 0.5]),
            Vertex::new([1.0, 0.0, 0.0], [f32::NAN, 0.0, 0.0], [0.5, 0.5]),
            Vertex::new([f32::INFINITY, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0]),
        ];
        generate_tangents(&mut vs, &[0, 1, 2, 1, 2, 3, 0, 0, 0, 0, 1, 99]);
        check_tangents(&vs);
    }

    #[test]
    fn normals_flat_and_smooth() {
        let vs = vec![
            Vertex::new([0.0, 0.0, 0.0], [0.0; 3], [0.0; 2]),
            Vertex::new([1.0, 0.0, 0.0], [0.0; 3], [0.0; 2]),
            Vertex::new([0.0, 1.0, 0.0], [0.0; 3], [0.0; 2]),
        ];
        let (fv, fi) = generate_flat_normals(&vs, &[0, 1, 2, 0, 5, 1]);
        assert_eq!(fi.len(), 3);
        assert_eq!(fv[0].normal, [0.0, 0.0, 1.0]);
        let mut sv = vs.clone();
        generate_smooth_normals(&mut sv, &[0, 1, 2]);
        assert_eq!(sv[2].normal, [0.0, 0.0, 1.0]);
    }

    #[test]
    fn aabb_ops() {
        let e = Aabb::empty();
        assert!(e.is_empty());
        let mut b = Aabb::empty();
        b.extend(DVec3::new(1.0, 2.0, 3.0));
        b.extend(DVec3::new(-1.0, 0.0, 1.0));
        assert!(!b.is_empty());
        assert_eq!(b.center(), DVec3::new(0.0, 1.0, 2.0));
        assert_eq!(b.extent(), DVec3::new(2.0, 2.0, 2.0));
        assert_eq!(e.union(&b), b);
        let t = b.transformed(&DMat4::from_translation(DVec3::X * 10.0));
        assert_eq!(t.min.x, 9.0);
        let r = b.transformed(&DMat4::from_rotation_y(std::f64::consts::FRAC_PI_2));
        assert!((r.extent() - DVec3::new(2.0, 2.0, 2.0)).length() < 1e-9);
        assert!(e.transformed(&DMat4::IDENTITY).is_empty());
    }

    #[test]
    fn mesh_validate() {
        let m = Mesh::new("m", vec![Vertex::default(); 3], vec![0, 1, 3], 0);
        assert!(m.validate().unwrap_err().contains("out of range"));
    }
}

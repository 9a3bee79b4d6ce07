//! Point clouds in a scene (from PLY files without faces) and the two other ways a PLY becomes
//! scene content: a triangle mesh (files with faces) and a colour volume (occupancy + average
//! colour per voxel). Points are drawn by `render::passes::point_splat` into the G-buffer and by
//! `render::passes::point_shadow` into the shadow map.
#![deny(unsafe_code)]
use std::path::Path;

use glam::{DMat3, DVec3, Vec3};

use super::load::LoadError;
use super::mesh::{generate_smooth_normals, generate_tangents, Aabb, Mesh, Vertex};
use super::volume::{SceneVolume, VolumeData, MAX_VOLUME_SIDE, MAX_VOLUME_VOXELS};
use crate::voxel::io::ply::PointCloud;

/// How big each point is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PointSize {
    /// A square-ish disc this many pixels across, whatever the distance.
    Screen(f32),
    /// A sphere impostor this many world units across (with its real depth).
    World(f32),
}

/// Largest accepted point count (32 bytes each on the GPU: 1 GiB).
pub const MAX_POINTS: usize = 1 << 25;

#[derive(Clone, Debug, PartialEq)]
pub struct ScenePointCloud {
    pub name: String,
    /// World position the points are relative to (the cloud's bounds centre; f64 so that far
    /// clouds keep their precision, like volumes).
    pub origin: DVec3,
    /// Positions relative to `origin`.
    pub positions: Vec<Vec3>,
    /// sRGB colour per point (white when the file has none).
    pub colors: Vec<[u8; 4]>,
    /// Unit normal per point: the file's, else estimated from the neighbours
    /// ([`super::point_normals`]); `Vec3::ZERO` where none could be found (the splat's sphere
    /// normal then shades it). `None` only for clouds built without normals.
    pub normals: Option<Vec<Vec3>>,
    pub size: PointSize,
    /// Whether the points cast shadows (discs into the shadow map; on by default).
    pub casts_shadow: bool,
}

impl ScenePointCloud {
    /// A cloud from parsed PLY points (non-finite points dropped), drawn at `size`, or at a
    /// world size from the point spacing when `None` (see [`auto_splat_size`]).
    pub fn from_points(name: &str, pc: &PointCloud, size: Option<PointSize>) -> Result<Self, String> {
        let keep: Vec<usize> = (0..pc.positions.len()).filter(|&i| pc.positions[i].iter().all(|c| c.is_finite())).collect();
        if keep.is_empty() {
            return Err(format!("point cloud '{name}' has no finite points"));
        }
        if keep.len() > MAX_POINTS {
            return Err(format!("point cloud '{name}': {} points exceed the limit of {MAX_POINTS}", keep.len()));
        }
        let b = Aabb::from_points(keep.iter().map(|&i| to_d(pc.positions[i])));
        let origin = b.center();
        let positions: Vec<Vec3> = keep.iter().map(|&i| (to_d(pc.positions[i]) - origin).as_vec3()).collect();
        let colors = keep.iter().map(|&i| pc.colors.as_ref().map(|c| c[i]).unwrap_or([255; 4])).collect();
        let auto = auto_splat_size(&b, keep.len());
        let normals = match &pc.normals {
            Some(n) => keep.iter().map(|&i| Vec3::from_array(n[i]).try_normalize().unwrap_or(Vec3::ZERO)).collect(),
            // neighbours within ~2.5 point spacings (about 20 points on a scanned surface)
            None => super::point_normals::estimate_normals(&positions, auto / 1.5 * 2.5),
        };
        let size = size.unwrap_or(PointSize::World(auto));
        Ok(Self { name: name.into(), origin, positions, colors, normals: Some(normals), size, casts_shadow: true })
    }

    pub fn len(&self) -> usize {
        self.positions.len()
    }

    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// World bounds of the point centres, grown by a splat radius.
    pub fn bounds(&self) -> Aabb {
        let b = Aabb::from_points(self.positions.iter().map(|p| self.origin + p.as_dvec3()));
        match self.size {
            PointSize::World(s) if !b.is_empty() => Aabb::new(b.min - DVec3::splat(s as f64 * 0.5), b.max + DVec3::splat(s as f64 * 0.5)),
            _ => b,
        }
    }
}

fn to_d(p: [f32; 3]) -> DVec3 {
    DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)
}

/// A splat diameter that closes the gaps of a scanned surface: for `n` points spread over a
/// surface about the size of the bounds' largest face, neighbours are about
/// sqrt(area / n) apart; splats 1.5 times that overlap.
pub fn auto_splat_size(b: &Aabb, n: usize) -> f32 {
    let e = b.max - b.min;
    let mut s = [e.x, e.y, e.z];
    s.sort_by(|a, b| b.total_cmp(a));
    let area = (s[0] * s[1]).max(s[0] * s[0] * 1e-4).max(1e-12);
    (1.5 * (area / n.max(1) as f64).sqrt()) as f32
}

/// A PLY with faces as a mesh (normals from the file, else smooth normals from the faces;
/// vertex colours are not kept: the mesh uses the default material).
pub fn mesh_from_ply(name: &str, pc: &PointCloud) -> Result<Mesh, String> {
    let mut vertices: Vec<Vertex> = pc
        .positions
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let n = pc.normals.as_ref().map(|n| Vec3::from_array(n[i]).try_normalize().unwrap_or(Vec3::Y)).unwrap_or(Vec3::Y);
            Vertex::new(*p, n.to_array(), [0.0, 0.0])
        })
        .collect();
    let indices: Vec<u32> = pc.faces.iter().flatten().copied().collect();
    if pc.normals.is_none() {
        generate_smooth_normals(&mut vertices, &indices);
    }
    generate_tangents(&mut vertices, &indices);
    let m = Mesh::new(name, vertices, indices, 0);
    m.validate().map_err(|e| format!("mesh '{name}': {e}"))?;
    Ok(m)
}

/// Voxelizes points into a colour volume whose longest side has `res` voxels (cubic voxels):
/// occupancy where at least one finite point falls, colour = the average of the points' colours
/// there (averaged in linear light, stored as sRGB). The volume sits where the points are.
pub fn points_to_volume(name: &str, pc: &PointCloud, res: u32) -> Result<SceneVolume, String> {
    if res == 0 || res > MAX_VOLUME_SIDE {
        return Err(format!("point cloud '{name}': voxel resolution {res} outside 1..={MAX_VOLUME_SIDE}"));
    }
    let pts: Vec<usize> = (0..pc.positions.len()).filter(|&i| pc.positions[i].iter().all(|c| c.is_finite())).collect();
    if pts.is_empty() {
        return Err(format!("point cloud '{name}' has no finite points"));
    }
    let b = Aabb::from_points(pts.iter().map(|&i| to_d(pc.positions[i])));
    let ext = b.max - b.min;
    let longest = ext.max_element();
    let vs = if longest > 0.0 { longest / res as f64 } else { 1.0 };
    let dims = [ext.x, ext.y, ext.z].map(|e| ((e / vs).ceil() as u32).clamp(1, res));
    let n = dims.iter().map(|&d| d as usize).product::<usize>();
    if n as u64 > MAX_VOLUME_VOXELS {
        return Err(format!("point cloud '{name}': {dims:?} voxels exceed the limit of {MAX_VOLUME_VOXELS}"));
    }
    let mut sum = vec![[0f32; 4]; n];
    for &i in &pts {
        let q = [0, 1, 2].map(|k| (((pc.positions[i][k] as f64 - b.min[k]) / vs) as u32).min(dims[k] - 1));
        let idx = q[0] as usize + dims[0] as usize * (q[1] as usize + dims[1] as usize * q[2] as usize);
        let c = pc.colors.as_ref().map(|c| c[i]).unwrap_or([255; 4]);
        let s = &mut sum[idx];
        for k in 0..3 {
            s[k] += super::transfer::srgb_to_linear(c[k] as f32 / 255.0);
        }
        s[3] += 1.0;
    }
    let data = sum
        .iter()
        .map(|s| if s[3] == 0.0 { [0; 4] } else { [linear_to_srgb(s[0] / s[3]), linear_to_srgb(s[1] / s[3]), linear_to_srgb(s[2] / s[3]), 255] })
        .collect();
    Ok(SceneVolume {
        name: name.into(),
        dims,
        origin: b.min,
        voxel_size: DVec3::splat(vs),
        data: VolumeData::Color(data),
        value_range: (0.0, 1.0),
        rotation: DMat3::IDENTITY,
    })
}


fn linear_to_srgb(l: f32) -> u8 {
    let c = if l <= 0.003_130_8 { l * 12.92 } else { 1.055 * l.powf(1.0 / 2.4) - 0.055 };
    (c.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// How a PLY file without faces enters a scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PlyAs {
    /// Splats or points (the default: world splats sized from the point spacing).
    Points(Option<PointSize>),
    /// A colour volume with this many voxels along the longest side.
    Voxels(u32),
}

/// Loads a `.ply`: with faces a mesh; without, a point cloud or a colour volume (`how`).
pub fn load_ply_scene(path: &Path, how: PlyAs) -> Result<super::Scene, LoadError> {
    let name = path.file_stem().and_then(|s| s.to_str()).unwrap_or("points").to_string();
    let pc = crate::voxel::io::ply::load_ply(path).map_err(super::volume::load_error_from_io)?;
    let mut scene = super::Scene::new(name.clone());
    if pc.is_mesh() {
        let mesh = mesh_from_ply(&name, &pc).map_err(|e| LoadError::malformed(path, e))?;
        scene.materials.push(super::Material::default());
        scene.meshes.push(mesh);
        let mut node = super::Node::new(name.clone(), glam::DAffine3::IDENTITY);
        node.meshes.push(0);
        scene.nodes.push(node);
        scene.models.push(super::Model::new(name, vec![0]));
        return Ok(scene);
    }
    match how {
        PlyAs::Points(size) => scene.point_clouds.push(ScenePointCloud::from_points(&name, &pc, size).map_err(|e| LoadError::malformed(path, e))?),
        PlyAs::Voxels(res) => scene.volumes.push(points_to_volume(&name, &pc, res).map_err(|e| LoadError::malformed(path, e))?),
    }
    Ok(scene)
}

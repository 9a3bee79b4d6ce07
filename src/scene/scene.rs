//! The scene: flat arrays of meshes, materials, textures, nodes, models, lights and cameras.
#![deny(unsafe_code)]

use glam::{DMat4, DVec3, Vec3};

use super::camera::{Camera, Projection};
use super::light::Light;
use super::material::Material;
use super::mesh::{Aabb, Mesh};
use super::model::{walk_nodes, Model, Node, WalkIssue};
use super::texture::TextureData;

/// One mesh placed in the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Instance {
    /// The node that places the mesh.
    pub node: usize,
    pub mesh: usize,
    pub world: DMat4,
    pub world_bounds: Aabb,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pub name: String,
    pub meshes: Vec<Mesh>,
    pub materials: Vec<Material>,
    /// `None` until streamed in.
    pub textures: Vec<Option<TextureData>>,
    pub nodes: Vec<Node>,
    pub models: Vec<Model>,
    pub lights: Vec<Light>,
    pub cameras: Vec<Camera>,
    /// Camera used for culling.
    pub main_camera: usize,
    /// Camera used for viewing.
    pub active_camera: usize,
    /// Global ambient colour.
    pub ambient: Vec3,
    /// Voxel volumes (colour or scalar grids placed in the world).
    pub volumes: Vec<super::volume::SceneVolume>,
    /// A procedural terrain streamed to the GPU around the camera (`render::terrain_stream`).
    pub terrain: Option<super::terrain_source::TerrainSource>,
    /// Point clouds (PLY files without faces), drawn as points or splats into the G-buffer.
    pub point_clouds: Vec<super::point_cloud::ScenePointCloud>,
}

impl Default for Scene {
    fn default() -> Self {
        Self {
            name: String::new(),
            meshes: Vec::new(),
            materials: Vec::new(),
            textures: Vec::new(),
            nodes: Vec::new(),
            models: Vec::new(),
            lights: Vec::new(),
            cameras: Vec::new(),
            main_camera: 0,
            active_camera: 0,
            ambient: Vec3::splat(0.03),
            volumes: Vec::new(),
            terrain: None,
            point_clouds: Vec::new(),
        }
    }
}

/// CPU memory a scene's data holds, by kind (`Scene::cpu_bytes`; `voxen info SCENE`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SceneBytes {
    /// Vertices and indices.
    pub meshes: u64,
    /// Decoded RGBA8 texels of the textures loaded so far.
    pub textures: u64,
    /// Voxel data of the volumes.
    pub volumes: u64,
    /// Positions, colours and normals of the point clouds.
    pub points: u64,
}

impl SceneBytes {
    pub fn total(&self) -> u64 {
        self.meshes + self.textures + self.volumes + self.points
    }
}

impl Scene {
    pub fn new(name: impl Into<String>) -> Self {
        Self { name: name.into(), ..Default::default() }
    }

    /// The bytes of the scene's vertex, index, texel, voxel and point data (not counting the
    /// small per-object records: nodes, materials, lights).
    pub fn cpu_bytes(&self) -> SceneBytes {
        use std::mem::size_of_val;
        let bytes = |n: usize| n as u64;
        SceneBytes {
            meshes: self.meshes.iter().map(|m| bytes(size_of_val(m.vertices.as_slice()) + size_of_val(m.indices.as_slice()))).sum(),
            textures: self.textures.iter().flatten().map(|t| bytes(t.rgba8.len())).sum(),
            volumes: self
                .volumes
                .iter()
                .map(|v| match &v.data {
                    super::volume::VolumeData::Color(c) => bytes(size_of_val(c.as_slice())),
                    super::volume::VolumeData::Scalar(c) => bytes(size_of_val(c.as_slice())),
                })
                .sum(),
            points: self
                .point_clouds
                .iter()
                .map(|c| bytes(size_of_val(c.positions.as_slice()) + size_of_val(c.colors.as_slice()) + c.normals.as_ref().map_or(0, |n| size_of_val(n.as_slice()))))
                .sum(),
        }
    }

    /// Every mesh instance with its world transform (model base × node chain). Cycles and bad
    /// indices are skipped (logged once per call).
    pub fn instances(&self) -> Vec<Instance> {
        let mut out = Vec::new();
        let mut issues = Vec::new();
        for model in &self.models {
            walk_nodes(
                &self.nodes,
                &model.roots,
                DMat4::from(model.world()),
                |n, world| {
                    for &m in &self.nodes[n].meshes {
                        if let Some(mesh) = self.meshes.get(m) {
                            out.push(Instance { node: n, mesh: m, world: *world, world_bounds: mesh.bounds.transformed(world) });
                        }
                    }
                },
                &mut issues,
            );
        }
        if let Some(first) = issues.first() {
            log::warn!("scene '{}': {} node graph problem(s) skipped, first: {first:?}", self.name, issues.len());
        }
        out
    }

    /// Node-graph problems (cycles, bad indices) reachable from the models.
    pub fn node_issues(&self) -> Vec<WalkIssue> {
        let mut issues = Vec::new();
        for model in &self.models {
            walk_nodes(&self.nodes, &model.roots, DMat4::from(model.world()), |_, _| {}, &mut issues);
        }
        issues
    }

    pub fn main_camera(&self) -> Option<&Camera> {
        self.cameras.get(self.main_camera)
    }

    pub fn active_camera(&self) -> Option<&Camera> {
        self.cameras.get(self.active_camera)
    }

    pub fn active_camera_mut(&mut self) -> Option<&mut Camera> {
        self.cameras.get_mut(self.active_camera)
    }

    /// Instances whose world bounds intersect the MAIN camera's frustum (all instances when
    /// there is no main camera).
    pub fn visible_instances(&self, aspect: f32) -> Vec<Instance> {
        let mut all = self.instances();
        if let Some(cam) = self.main_camera() {
            let f = cam.frustum(aspect);
            all.retain(|i| f.intersects_aabb(&i.world_bounds));
        }
        all
    }

    /// World bounds of all instances and volumes.
    pub fn bounds(&self) -> Aabb {
        let meshes = self.instances().iter().fold(Aabb::empty(), |b, i| b.union(&i.world_bounds));
        let b = self.volumes.iter().fold(meshes, |b, v| b.union(&v.bounds()));
        let b = self.point_clouds.iter().fold(b, |b, c| b.union(&c.bounds()));
        match (&self.terrain, self.active_camera()) {
            (Some(t), Some(c)) => b.union(&t.bounds_around(c.position)),
            _ => b,
        }
    }

    /// For loaded files without lights or cameras: adds a shadow-casting sun when there are no
    /// lights, and a camera "main" framing `bounds()` from above-front when there are no cameras.
    pub fn add_default_lighting_and_camera(&mut self) {
        if self.lights.is_empty() {
            let mut sun = Light::directional("sun", Vec3::new(-0.4, -1.0, -0.3), Vec3::new(1.0, 0.96, 0.9), 3.0);
            sun.casts_shadow = true;
            sun.ambient = Vec3::splat(0.1);
            self.lights.push(sun);
        }
        if self.cameras.is_empty() {
            let b = self.bounds();
            let (center, radius) = if b.is_empty() { (DVec3::ZERO, 1.0) } else { (b.center(), b.radius().max(1e-3)) };
            let fov = 60f32.to_radians();
            let dist = radius / (fov as f64 * 0.5).tan() * 1.1;
            let eye = center + DVec3::new(0.0, 0.45, 1.0).normalize() * dist;
            let mut cam = Camera::look_at("main", eye, center, fov);
            cam.projection = Projection::Perspective { fov_y: fov, near: (radius * 1e-3).clamp(1e-4, 0.1) as f32 };
            cam.speed = (radius as f32 * 0.5).clamp(0.1, 1e4);
            self.cameras.push(cam);
        }
        if self.main_camera >= self.cameras.len() {
            self.main_camera = 0;
        }
        if self.active_camera >= self.cameras.len() {
            self.active_camera = 0;
        }
    }

    /// Appends `other`, re-basing all its indices. Cameras/lights are appended; this scene's
    /// main/active camera stay (or become `other`'s when this scene had none).
    pub fn merge(&mut self, other: Scene) {
        let (mo, to, no, meo, co) =
            (self.materials.len(), self.textures.len(), self.nodes.len(), self.meshes.len(), self.cameras.len());
        let had_cameras = !self.cameras.is_empty();
        self.textures.extend(other.textures);
        self.materials.extend(other.materials.into_iter().map(|mut m| {
            for t in m.maps.iter_mut() {
                t.texture += to;
            }
            m
        }));
        self.meshes.extend(other.meshes.into_iter().map(|mut m| {
            m.material += mo;
            m
        }));
        self.nodes.extend(other.nodes.into_iter().map(|mut n| {
            n.children.iter_mut().for_each(|c| *c += no);
            n.meshes.iter_mut().for_each(|m| *m += meo);
            n
        }));
        self.models.extend(other.models.into_iter().map(|mut m| {
            m.roots.iter_mut().for_each(|r| *r += no);
            m
        }));
        self.lights.extend(other.lights);
        self.cameras.extend(other.cameras);
        self.volumes.extend(other.volumes);
        if !had_cameras {
            self.main_camera = other.main_camera + co;
            self.active_camera = other.active_camera + co;
        }
    }

    /// Number of textures still `None`.
    pub fn pending_textures(&self) -> usize {
        self.textures.iter().filter(|t| t.is_none()).count()
    }

    /// How many material maps use texture `i`.
    pub fn texture_users(&self, i: usize) -> usize {
        self.materials.iter().map(|m| m.maps.iter().filter(|(_, r)| r.texture == i).count()).sum()
    }

    /// Removes texture `i`, which no material may use; the maps of later textures are
    /// renumbered. Refused while textures stream in (they arrive by index).
    pub fn remove_texture(&mut self, i: usize) -> Result<(), String> {
        if i >= self.textures.len() {
            return Err(format!("texture {i}: no such texture ({} textures)", self.textures.len()));
        }
        let users = self.texture_users(i);
        if users > 0 {
            return Err(format!("texture {i}: used by {users} material maps"));
        }
        if self.pending_textures() > 0 {
            return Err(format!("texture {i}: {} textures are still loading", self.pending_textures()));
        }
        self.textures.remove(i);
        for m in &mut self.materials {
            for r in m.maps.iter_mut() {
                if r.texture > i {
                    r.texture -= 1;
                }
            }
        }
        Ok(())
    }

    pub fn triangle_count(&self) -> usize {
        self.meshes.iter().map(Mesh::triangle_count).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::super::mesh::Vertex;
    use super::*;
    use glam::DAffine3;

    fn one_box_scene(x: f64) -> Scene {
        let mut s = Scene::new("t");
        let vs = vec![
            Vertex::new([-1.0, -1.0, -1.0], [0.0, 1.0, 0.0], [0.0; 2]),
            Vertex::new([1.0, 1.0, 1.0], [0.0, 1.0, 0.0], [0.0; 2]),
            Vertex::new([1.0, -1.0, 1.0], [0.0, 1.0, 0.0], [0.0; 2]),
        ];
        s.meshes.push(Mesh::new("m", vs, vec![0, 1, 2], 0));
        s.materials.push(Material::default());
        s.nodes.push(Node::new("n", DAffine3::from_translation(DVec3::new(x, 0.0, 0.0))).with_meshes(vec![0]));
        s.models.push(Model::new("model", vec![0]));
        s
    }

    #[test]
    fn instances_bounds_culling_merge() {
        let mut s = one_box_scene(5.0);
        s.models[0].base = DAffine3::from_translation(DVec3::new(0.0, 0.0, -10.0));
        let inst = s.instances();
        assert_eq!(inst.len(), 1);
        assert_eq!(inst[0].world_bounds.min, DVec3::new(4.0, -1.0, -11.0));
        assert_eq!(s.bounds(), inst[0].world_bounds);
        s.add_default_lighting_and_camera();
        assert_eq!((s.lights.len(), s.cameras.len()), (1, 1));
        assert_eq!(s.visible_instances(1.0).len(), 1, "default camera frames the scene");
        // a main camera looking away culls; the active camera does not matter
        s.cameras.push(Camera::look_at("away", DVec3::new(5.0, 0.0, -5.0), DVec3::new(5.0, 0.0, 100.0), 1.0));
        s.main_camera = 1;
        assert!(s.visible_instances(1.0).is_empty());
        s.main_camera = 0;
        s.active_camera = 1;
        assert_eq!(s.visible_instances(1.0).len(), 1);

        let mut other = one_box_scene(-5.0);
        other.textures.push(None);
        other.materials[0].maps.base_color = Some(crate::scene::texture::TextureRef::new(0, true));
        s.textures.push(None);
        s.merge(other);
        assert_eq!(s.meshes[1].material, 1);
        assert_eq!(s.materials[1].maps.base_color.map(|t| t.texture), Some(1));
        assert_eq!(s.models[1].roots, vec![1]);
        assert_eq!(s.nodes[1].meshes, vec![1]);
        assert_eq!(s.instances().len(), 2);
    }

    #[test]
    fn removing_an_unused_texture_renumbers_the_later_ones() {
        let mut s = one_box_scene(0.0);
        let t = |name: &str| Some(crate::scene::texture::TextureData::new(name, 1, 1, vec![0; 4]).unwrap());
        s.textures = vec![t("a"), t("unused"), t("c")];
        s.materials[0].maps.base_color = Some(crate::scene::texture::TextureRef::new(0, true));
        s.materials[0].maps.normal = Some(crate::scene::texture::TextureRef::new(2, false));
        assert_eq!((s.texture_users(0), s.texture_users(1), s.texture_users(2)), (1, 0, 1));
        assert!(s.remove_texture(0).unwrap_err().contains("used by 1"));
        assert!(s.remove_texture(3).is_err());
        s.remove_texture(1).unwrap();
        assert_eq!(s.textures.iter().map(|t| t.as_ref().unwrap().name.as_str()).collect::<Vec<_>>(), ["a", "c"]);
        assert_eq!(s.materials[0].maps.normal.map(|r| r.texture), Some(1), "the later texture's map was not renumbered");
        assert_eq!(s.materials[0].maps.base_color.map(|r| r.texture), Some(0));
        // While a texture streams in, nothing is removed.
        s.textures.push(None);
        s.textures.push(t("d"));
        assert!(s.remove_texture(3).unwrap_err().contains("still loading"));
        assert_eq!(s.textures.len(), 4);
    }

    #[test]
    fn cycles_do_not_hang() {
        let mut s = one_box_scene(0.0);
        s.nodes.push(Node::new("loop", DAffine3::IDENTITY).with_meshes(vec![0, 42]));
        s.nodes[0].children = vec![1];
        s.nodes[1].children = vec![0, 1];
        assert_eq!(s.instances().len(), 2);
        assert_eq!(s.node_issues().len(), 2);
        assert!(!s.bounds().is_empty());
    }

    #[test]
    fn empty_scene_defaults() {
        let mut s = Scene::default();
        assert!(s.bounds().is_empty());
        s.add_default_lighting_and_camera();
        assert!(s.active_camera().is_some_and(|c| c.position.is_finite()));
        assert!(s.visible_instances(0.0).is_empty());
    }
}

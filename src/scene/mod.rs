//! Scene domain (CPU only, no Vulkan): cameras, lights, materials, textures, meshes, node trees,
//! frustum culling, file loading (glTF, OBJ) and asynchronous asset streaming.
#![deny(unsafe_code)]

pub mod assets;
pub mod camera;
pub mod controller;
pub mod demo;
pub mod frustum;
pub mod light;
pub mod load;
pub mod material;
pub mod mesh;
pub mod model;
pub mod pick;
pub mod point_cloud;
pub mod point_normals;
pub mod primitives;
#[allow(clippy::module_inception)]
pub mod scene;
pub mod texture;
pub mod volume;
pub mod transfer;
pub mod terrain_source;

pub use camera::{yaw_pitch_from_direction, Camera, Projection, MAX_PITCH};
pub use controller::{FpsController, MoveInput};
pub use frustum::Frustum;
pub use light::{Light, LightKind};
pub use material::{AlphaMode, Material, MaterialMaps};
pub use mesh::{generate_flat_normals, generate_smooth_normals, generate_tangents, Aabb, Mesh, Vertex};
pub use model::{walk_nodes, Model, Node, TransformOrigin, WalkIssue};
pub use scene::{Instance, Scene, SceneBytes};
pub use texture::{Filter, SamplerDesc, TextureData, TextureRef, Wrap};
pub use load::{decode_texture, load_scene, load_scene_blocking, LoadError, PendingTexture, TextureSource};
pub use assets::{apply_texture, AssetEvent, AssetLoader};
pub use demo::demo_scene;
pub use volume::{SceneVolume, VolumeData};
pub use point_cloud::{PlyAs, PointSize, ScenePointCloud};
pub use terrain_source::{terrain_scene, TerrainSource};

//! Meshes: every mesh with its vertex and triangle counts, CPU bytes, local bounds, material
//! and the nodes that draw it.
#![deny(unsafe_code)]
use super::{Tool, ToolModel};
use crate::scene::{Scene, Vertex};

pub struct Meshes;

/// Indices of the nodes whose mesh list contains `mesh`.
pub fn nodes_using(scene: &Scene, mesh: usize) -> Vec<usize> {
    scene.nodes.iter().enumerate().filter(|(_, n)| n.meshes.contains(&mesh)).map(|(i, _)| i).collect()
}

impl Tool for Meshes {
    fn name(&self) -> &'static str {
        "Meshes"
    }

    fn ui(&mut self, ui: &mut egui::Ui, m: &mut ToolModel) {
        let s = &*m.scene;
        ui.label(format!("{} meshes, {} triangles", s.meshes.len(), s.triangle_count()));
        for (i, mesh) in s.meshes.iter().enumerate() {
            egui::CollapsingHeader::new(format!("{i}: {}", mesh.name)).id_salt(("voxen.mesh", i)).show(ui, |ui| {
                let bytes = mesh.vertices.len() * std::mem::size_of::<Vertex>() + mesh.indices.len() * 4;
                ui.label(format!("{} vertices, {} triangles, {:.1} KiB", mesh.vertices.len(), mesh.indices.len() / 3, bytes as f64 / 1024.0));
                let (a, b) = (mesh.bounds.min, mesh.bounds.max);
                ui.label(format!("bounds ({:.2} {:.2} {:.2}) .. ({:.2} {:.2} {:.2})", a.x, a.y, a.z, b.x, b.y, b.z));
                let mat = s.materials.get(mesh.material).map(|m| m.name.as_str()).unwrap_or("default");
                ui.label(format!("material {}: {mat}", mesh.material));
                let nodes: Vec<String> = nodes_using(s, i).iter().map(|&n| s.nodes[n].name.clone()).collect();
                ui.label(format!("nodes: {}", if nodes.is_empty() { "none".into() } else { nodes.join(", ") }));
            });
        }
    }
}

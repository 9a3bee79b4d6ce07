//! Textures: every scene texture with its size, format, mip count, bytes, the sampler and the
//! materials that use it, beside a thumbnail (`ui::thumbnails`; textures still streaming in are
//! listed as loading), and Delete for a texture no material uses (`Scene::remove_texture`; the
//! viewer renumbers the GPU copy on `UiAction::TextureRemoved`).
#![deny(unsafe_code)]
use super::{Tool, ToolModel, UiAction};

pub struct Textures;

/// Mip levels of a full chain for a `w` x `h` image.
pub fn mip_count(w: u32, h: u32) -> u32 {
    32 - w.max(h).max(1).leading_zeros()
}

impl Tool for Textures {
    fn name(&self) -> &'static str {
        "Textures"
    }

    fn ui(&mut self, ui: &mut egui::Ui, m: &mut ToolModel) {
        let s = &*m.scene;
        let mut delete = None;
        ui.label(format!("{} textures, {} loading", s.textures.len(), s.pending_textures()));
        for (i, t) in s.textures.iter().enumerate() {
            let users: Vec<(&str, &str, &crate::scene::TextureRef)> =
                s.materials.iter().flat_map(|mat| mat.maps.iter().filter(|(_, r)| r.texture == i).map(move |(slot, r)| (mat.name.as_str(), slot, r))).collect();
            let srgb = users.iter().any(|(_, _, r)| r.srgb);
            let mips = users.iter().any(|(_, _, r)| r.sampler.mipmaps);
            let title = match t {
                Some(t) => format!("{i}: {} {}x{}", t.name, t.width, t.height),
                None => format!("{i}: loading"),
            };
            ui.horizontal(|ui| {
                let unused = users.is_empty() && s.pending_textures() == 0;
                let why = if !users.is_empty() { "used by a material" } else { "wait until every texture has loaded" };
                if ui.add_enabled(unused, egui::Button::new(format!("Delete {i}"))).on_disabled_hover_text(why).clicked() {
                    delete = Some(i);
                }
                crate::ui::thumbnails::show(ui, &s.textures, m.scene_generation, i, 48.0);
                egui::CollapsingHeader::new(title).id_salt(("voxen.texture", i)).show(ui, |ui| {
                    if let Some(t) = t {
                        let levels = if mips { mip_count(t.width, t.height) } else { 1 };
                        ui.label(format!("format {}, {levels} mips, {:.1} KiB (level 0)", if srgb { "R8G8B8A8_SRGB" } else { "R8G8B8A8_UNORM" }, t.rgba8.len() as f64 / 1024.0));
                    }
                    for (mat, slot, r) in &users {
                        ui.small(format!("{mat}.{slot}: {:?}", r.sampler));
                    }
                });
            });
        }
        if let Some(i) = delete {
            match m.scene.remove_texture(i) {
                Ok(()) => {
                    m.actions.push(UiAction::TextureRemoved(i));
                    // Later textures moved down one index: their thumbnails are made again.
                    crate::ui::thumbnails::clear(ui.ctx());
                    m.status.push(format!("texture {i} deleted"));
                }
                Err(e) => m.status.push(format!("delete: {e}")),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn mip_count_of_a_full_chain() {
        assert_eq!(super::mip_count(1, 1), 1);
        assert_eq!(super::mip_count(256, 16), 9);
        assert_eq!(super::mip_count(300, 2), 9);
    }
}

//! Texture thumbnails for the Textures and Materials tools: each scene texture downsampled on
//! the CPU (box filter) to at most `MAX_SIDE` pixels and uploaded once as an egui managed
//! texture. The cache lives in the egui context (shared by both tools), keyed by texture index
//! and scene generation; a new generation (another scene) drops every handle, which frees the
//! egui textures. Textures still streaming in (`None`) get no thumbnail.
#![deny(unsafe_code)]
use crate::scene::TextureData;
use std::collections::HashMap;

/// Longest side of a thumbnail in pixels.
pub const MAX_SIDE: u32 = 128;

#[derive(Clone, Default)]
struct Cache {
    generation: u64,
    handles: HashMap<usize, egui::TextureHandle>,
}

fn cache_id() -> egui::Id {
    egui::Id::new("voxen.thumbnails")
}

/// Size of the thumbnail of a `w` x `h` image: the longest side at most `max`, aspect kept.
pub fn thumbnail_size(w: u32, h: u32, max: u32) -> [u32; 2] {
    let long = w.max(h).max(1);
    if long <= max {
        return [w.max(1), h.max(1)];
    }
    let scale = |v: u32| ((v as u64 * max as u64 + long as u64 / 2) / long as u64).max(1) as u32;
    [scale(w), scale(h)]
}

/// `t` box-filtered down to at most `max` pixels on its longest side (each thumbnail pixel is
/// the mean of the source pixels it covers).
pub fn downsample(t: &TextureData, max: u32) -> egui::ColorImage {
    let [ow, oh] = thumbnail_size(t.width, t.height, max);
    let (w, h) = (t.width as usize, t.height as usize);
    let mut pixels = Vec::with_capacity((ow * oh) as usize);
    for y in 0..oh as usize {
        let (y0, y1) = (y * h / oh as usize, ((y + 1) * h / oh as usize).max(y * h / oh as usize + 1));
        for x in 0..ow as usize {
            let (x0, x1) = (x * w / ow as usize, ((x + 1) * w / ow as usize).max(x * w / ow as usize + 1));
            let mut sum = [0u32; 4];
            for sy in y0..y1 {
                for sx in x0..x1 {
                    let p = &t.rgba8[(sy * w + sx) * 4..][..4];
                    for c in 0..4 {
                        sum[c] += p[c] as u32;
                    }
                }
            }
            let n = ((y1 - y0) * (x1 - x0)) as u32;
            let [r, g, b, a] = sum.map(|s| ((s + n / 2) / n) as u8);
            pixels.push(egui::Color32::from_rgba_unmultiplied(r, g, b, a));
        }
    }
    egui::ColorImage::new([ow as usize, oh as usize], pixels)
}

/// Drops every cached thumbnail when the scene generation changed (called once a frame).
pub fn sync(ctx: &egui::Context, generation: u64) {
    ctx.data_mut(|d| {
        let c = d.get_temp_mut_or_default::<Cache>(cache_id());
        if c.generation != generation {
            c.handles.clear();
            c.generation = generation;
        }
    });
}

/// Drops every cached thumbnail (the scene's texture list was renumbered).
pub fn clear(ctx: &egui::Context) {
    ctx.data_mut(|d| d.get_temp_mut_or_default::<Cache>(cache_id()).handles.clear());
}

/// The thumbnail of scene texture `index` (uploaded on first use); `None` while it streams in.
pub fn thumbnail(ctx: &egui::Context, textures: &[Option<TextureData>], generation: u64, index: usize) -> Option<egui::TextureHandle> {
    let tex = textures.get(index)?.as_ref()?;
    sync(ctx, generation);
    if let Some(h) = ctx.data_mut(|d| d.get_temp_mut_or_default::<Cache>(cache_id()).handles.get(&index).cloned()) {
        return Some(h);
    }
    let handle = ctx.load_texture(format!("voxen.thumbnail.{generation}.{index}"), downsample(tex, MAX_SIDE), egui::TextureOptions::LINEAR);
    ctx.data_mut(|d| d.get_temp_mut_or_default::<Cache>(cache_id()).handles.insert(index, handle.clone()));
    Some(handle)
}

/// How many thumbnails are cached (and which scene generation they belong to).
pub fn cached(ctx: &egui::Context) -> (usize, u64) {
    ctx.data_mut(|d| {
        let c = d.get_temp_mut_or_default::<Cache>(cache_id());
        (c.handles.len(), c.generation)
    })
}

/// Shows the thumbnail of texture `index` at most `side` points large, or "loading".
pub fn show(ui: &mut egui::Ui, textures: &[Option<TextureData>], generation: u64, index: usize, side: f32) {
    match thumbnail(ui.ctx(), textures, generation, index) {
        Some(h) => {
            let name = textures[index].as_ref().map(|t| t.name.as_str()).unwrap_or_default();
            ui.add(egui::Image::new(&h).max_size(egui::vec2(side, side)).alt_text(format!("thumbnail {index}: {name}")));
        }
        None => {
            ui.label("loading");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_keep_the_aspect_and_the_limit() {
        assert_eq!(thumbnail_size(64, 32, 128), [64, 32]);
        assert_eq!(thumbnail_size(1024, 256, 128), [128, 32]);
        assert_eq!(thumbnail_size(300, 2, 128), [128, 1]);
    }

    #[test]
    fn box_filter_averages_the_covered_pixels() {
        // 4x2: left 2x2 block black, right 2x2 block white -> 2x1 at max 2.
        let mut px = Vec::new();
        for _y in 0..2 {
            for x in 0..4 {
                let v = if x < 2 { 0 } else { 255 };
                px.extend_from_slice(&[v, v, v, 255]);
            }
        }
        let t = TextureData::new("t", 4, 2, px).unwrap();
        let img = downsample(&t, 2);
        assert_eq!(img.size, [2, 1]);
        assert_eq!(img.pixels[0], egui::Color32::from_rgba_unmultiplied(0, 0, 0, 255));
        assert_eq!(img.pixels[1], egui::Color32::from_rgba_unmultiplied(255, 255, 255, 255));
    }
}

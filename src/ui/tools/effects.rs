//! Effects: SSAO, fog, rim light, bloom (with its colour weight), FXAA (with show edges),
//! parallax mapping, the anti-aliasing mode (TAA and its knobs), image-based lighting and
//! voxel cone-traced GI, each with its parameters.
#![deny(unsafe_code)]
use super::{Tool, ToolModel};
use crate::settings::{AaMode, GiMode};
use crate::ui::widgets::{color, knob};

pub struct Effects;

impl Tool for Effects {
    fn name(&self) -> &'static str {
        "Effects"
    }

    fn ui(&mut self, ui: &mut egui::Ui, m: &mut ToolModel) {
        let s = &mut *m.settings;
        ui.checkbox(&mut s.ssao.enabled, "SSAO");
        if s.ssao.enabled {
            knob(ui, &mut s.ssao.radius, "ssao.radius");
            knob(ui, &mut s.ssao.bias, "ssao.bias");
            knob(ui, &mut s.ssao.strength, "ssao.strength");
            knob(ui, &mut s.ssao.samples, "ssao.samples");
            knob(ui, &mut s.ssao.blur_radius, "ssao.blur_radius");
            ui.checkbox(&mut s.ssao.half_resolution, "SSAO half resolution");
        }
        ui.separator();
        let a = &mut s.atmosphere;
        ui.checkbox(&mut a.fog, "fog");
        if a.fog {
            color(ui, &mut a.fog_color, "atmosphere.fog_color");
            knob(ui, &mut a.fog_density, "atmosphere.fog_density");
            knob(ui, &mut a.fog_exponent, "atmosphere.fog_exponent");
        }
        ui.checkbox(&mut a.rim, "rim light");
        if a.rim {
            knob(ui, &mut a.rim_multiplier, "atmosphere.rim_multiplier");
            knob(ui, &mut a.rim_start, "atmosphere.rim_start");
            knob(ui, &mut a.rim_end, "atmosphere.rim_end");
        }
        ui.separator();
        let b = &mut s.bloom;
        ui.checkbox(&mut b.enabled, "bloom");
        if b.enabled {
            knob(ui, &mut b.threshold, "bloom.threshold");
            for w in &mut b.weights {
                knob(ui, w, "bloom.weights");
            }
            knob(ui, &mut b.strength, "bloom.strength");
            knob(ui, &mut b.passes, "bloom.passes");
            ui.checkbox(&mut b.quarter_resolution, "bloom at quarter resolution");
            knob(ui, &mut b.max_value, "bloom.max_value");
        }
        ui.separator();
        let f = &mut s.fxaa;
        ui.checkbox(&mut f.enabled, "FXAA");
        if f.enabled {
            knob(ui, &mut f.subpixel, "fxaa.subpixel");
            knob(ui, &mut f.edge_threshold, "fxaa.edge_threshold");
            knob(ui, &mut f.edge_threshold_min, "fxaa.edge_threshold_min");
            ui.checkbox(&mut f.show_edges, "FXAA show edges");
        }
        ui.separator();
        let p = &mut s.parallax;
        ui.checkbox(&mut p.enabled, "parallax mapping");
        if p.enabled {
            knob(ui, &mut p.scale, "parallax.scale");
            knob(ui, &mut p.min_steps, "parallax.min_steps");
            knob(ui, &mut p.max_steps, "parallax.max_steps");
            knob(ui, &mut p.refinement_steps, "parallax.refinement_steps");
        }
        ui.separator();
        // Anti-aliasing: one of off / FXAA / TAA (the FXAA knobs are above).
        let mut aa = s.aa_mode();
        egui::ComboBox::from_label("anti-aliasing").selected_text(aa.name()).show_ui(ui, |ui| {
            for m in [AaMode::Off, AaMode::Fxaa, AaMode::Taa] {
                ui.selectable_value(&mut aa, m, m.name());
            }
        });
        if aa != s.aa_mode() {
            s.set_aa_mode(aa);
        }
        if s.taa.enabled {
            let t = &mut s.taa;
            knob(ui, &mut t.blend, "taa.blend");
            knob(ui, &mut t.sharpen, "taa.sharpen");
            knob(ui, &mut t.depth_tolerance, "taa.depth_tolerance");
            knob(ui, &mut t.jitter_samples, "taa.jitter_samples");
            ui.checkbox(&mut t.clamp, "TAA neighbourhood clamp");
            ui.checkbox(&mut t.motion_vectors, "TAA per-object motion vectors");
        }
        ui.separator();
        let l = &mut s.ibl;
        ui.checkbox(&mut l.enabled, "image-based lighting");
        if l.enabled {
            knob(ui, &mut l.intensity, "ibl.intensity");
            ui.checkbox(&mut l.specular, "IBL specular");
            ui.checkbox(&mut l.diffuse, "IBL diffuse");
        }
        ui.separator();
        let g = &mut s.gi;
        egui::ComboBox::from_label("global illumination").selected_text(g.mode.name()).show_ui(ui, |ui| {
            for m in GiMode::ALL {
                ui.selectable_value(&mut g.mode, m, m.name());
            }
        });
        if g.mode != GiMode::Off {
            egui::ComboBox::from_label("GI layout").selected_text(g.layout.name()).show_ui(ui, |ui| {
                for l in crate::settings::GiLayout::ALL {
                    ui.selectable_value(&mut g.layout, l, l.name());
                }
            });
            knob(ui, &mut g.resolution, "gi.resolution");
            if g.layout == crate::settings::GiLayout::Clipmap {
                knob(ui, &mut g.clip_levels, "gi.clip_levels");
                knob(ui, &mut g.clip_voxel, "gi.clip_voxel");
            }
            egui::ComboBox::from_label("GI diffuse cones").selected_text(g.cones.to_string()).show_ui(ui, |ui| {
                for c in crate::settings::CONE_COUNTS {
                    ui.selectable_value(&mut g.cones, c, c.to_string());
                }
            });
            knob(ui, &mut g.aperture_deg, "gi.aperture_deg");
            knob(ui, &mut g.step, "gi.step");
            knob(ui, &mut g.max_distance, "gi.max_distance");
            knob(ui, &mut g.cone_offset, "gi.cone_offset");
            knob(ui, &mut g.bias, "gi.bias");
            knob(ui, &mut g.strength, "gi.strength");
            egui::ComboBox::from_label("GI mips").selected_text(g.mips.name()).show_ui(ui, |ui| {
                for m in crate::settings::GiMips::ALL {
                    ui.selectable_value(&mut g.mips, m, m.name());
                }
            });
            if g.mips == crate::settings::GiMips::Isotropic {
                knob(ui, &mut g.opacity_max, "gi.opacity_max");
            }
            ui.checkbox(&mut g.ao, "GI cone-traced AO");
            ui.checkbox(&mut g.specular, "GI specular cone");
            ui.checkbox(&mut g.shadow_map, "GI sun shadows from the shadow map");
            ui.checkbox(&mut g.half_res, "GI half-resolution tracing");
            ui.checkbox(&mut g.temporal, "GI temporal accumulation");
            if g.temporal {
                knob(ui, &mut g.temporal_blend, "gi.temporal_blend");
            }
        }
    }
}

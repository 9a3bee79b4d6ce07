//! `src/gpu_types.rs` (the source of truth) against the GLSL mirror: every member offset of every
//! shared struct, as reflected from the compiled SPIR-V, equals the Rust `offset_of!`.
use std::collections::HashMap;
use std::mem::offset_of;
use voxen::gpu_types::*;
use voxen::shaders::gen;

/// struct name → (member index → (name, offset)), from OpName / OpMemberName / OpMemberDecorate.
fn reflect_structs(spirv: &[u8]) -> HashMap<String, Vec<(String, u32)>> {
    let words: Vec<u32> = spirv.chunks_exact(4).map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect();
    assert_eq!(words[0], 0x0723_0203, "SPIR-V magic");
    let string = |ws: &[u32]| -> String {
        let bytes: Vec<u8> = ws.iter().flat_map(|w| w.to_le_bytes()).take_while(|&b| b != 0).collect();
        String::from_utf8_lossy(&bytes).into_owned()
    };
    let mut names: HashMap<u32, String> = HashMap::new();
    let mut members: HashMap<(u32, u32), String> = HashMap::new();
    let mut offsets: HashMap<(u32, u32), u32> = HashMap::new();
    let mut i = 5;
    while i < words.len() {
        let (count, op) = ((words[i] >> 16) as usize, words[i] & 0xffff);
        let ins = &words[i..i + count.max(1)];
        match op {
            5 => {
                names.insert(ins[1], string(&ins[2..]));
            }
            6 => {
                members.insert((ins[1], ins[2]), string(&ins[3..]));
            }
            72 if ins[3] == 35 => {
                offsets.insert((ins[1], ins[2]), ins[4]);
            }
            _ => {}
        }
        i += count.max(1);
    }
    let mut out: HashMap<String, Vec<(String, u32)>> = HashMap::new();
    for ((ty, m), off) in offsets {
        let Some(n) = names.get(&ty) else { continue };
        let member = members.get(&(ty, m)).cloned().unwrap_or_default();
        let v = out.entry(n.clone()).or_default();
        v.push((member, off));
        v.sort_by_key(|x| x.1);
    }
    out
}

fn check(shader: &[u8], file: &str, name: &str, expected: &[(&str, usize)]) {
    let structs = reflect_structs(shader);
    let got = structs.get(name).unwrap_or_else(|| panic!("{file}: struct {name} not found in SPIR-V"));
    let got: Vec<(String, u32)> = got.clone();
    let want: Vec<(String, u32)> = expected.iter().map(|(n, o)| (n.to_string(), *o as u32)).collect();
    assert_eq!(got, want, "{file}: {name} offsets (GLSL) differ from src/gpu_types.rs");
}

#[test]
fn frame_constants_match() {
    check(gen::lighting_comp::SPIRV, "lighting.comp", "FrameConstants", &[
        ("view_proj", offset_of!(FrameConstants, view_proj)),
        ("inv_view_proj", offset_of!(FrameConstants, inv_view_proj)),
        ("view", offset_of!(FrameConstants, view)),
        ("viewport", offset_of!(FrameConstants, viewport)),
        ("ambient", offset_of!(FrameConstants, ambient)),
        ("background", offset_of!(FrameConstants, background)),
        ("camera", offset_of!(FrameConstants, camera)),
        ("counts", offset_of!(FrameConstants, counts)),
        ("fog", offset_of!(FrameConstants, fog)),
        ("fog_rim", offset_of!(FrameConstants, fog_rim)),
    ]);
}

#[test]
fn light_instance_material_match() {
    check(gen::lighting_comp::SPIRV, "lighting.comp", "GpuLight", &[
        ("position", offset_of!(GpuLight, position)),
        ("direction", offset_of!(GpuLight, direction)),
        ("ambient", offset_of!(GpuLight, ambient)),
        ("diffuse", offset_of!(GpuLight, diffuse)),
        ("specular", offset_of!(GpuLight, specular)),
        ("attenuation", offset_of!(GpuLight, attenuation)),
    ]);
    check(gen::gbuffer_vert::SPIRV, "gbuffer.vert", "GpuInstance", &[
        ("model", offset_of!(GpuInstance, model)),
        ("normal", offset_of!(GpuInstance, normal)),
    ]);
    check(gen::gbuffer_frag::SPIRV, "gbuffer.frag", "GpuMaterial", &[
        ("base_color", offset_of!(GpuMaterial, base_color)),
        ("emissive", offset_of!(GpuMaterial, emissive)),
        ("ambient", offset_of!(GpuMaterial, ambient)),
        ("diffuse", offset_of!(GpuMaterial, diffuse)),
        ("specular", offset_of!(GpuMaterial, specular)),
        ("pbr", offset_of!(GpuMaterial, pbr)),
        ("extra", offset_of!(GpuMaterial, extra)),
        ("flags", offset_of!(GpuMaterial, flags)),
    ]);
}

#[test]
fn shadow_constants_match() {
    check(gen::lighting_shadow_comp::SPIRV, "lighting_shadow.comp", "ShadowConstants", &[
        ("light_view_proj", offset_of!(ShadowConstants, light_view_proj)),
        ("camera_offset", offset_of!(ShadowConstants, camera_offset)),
        ("params", offset_of!(ShadowConstants, params)),
        ("texel", offset_of!(ShadowConstants, texel)),
        ("cascade_view_proj", offset_of!(ShadowConstants, cascade_view_proj)),
        ("splits", offset_of!(ShadowConstants, splits)),
        ("cascade_texel", offset_of!(ShadowConstants, cascade_texel)),
        ("cascade", offset_of!(ShadowConstants, cascade)),
        ("spot_view_proj", offset_of!(ShadowConstants, spot_view_proj)),
        ("spot_lights", offset_of!(ShadowConstants, spot_lights)),
        ("spot_texel", offset_of!(ShadowConstants, spot_texel)),
        ("spot", offset_of!(ShadowConstants, spot)),
    ]);
}

#[test]
fn push_constants_match() {
    check(gen::gbuffer_vert::SPIRV, "gbuffer.vert", "DrawPush", &[
        ("instance", offset_of!(DrawPush, instance)),
        ("material", offset_of!(DrawPush, material)),
        ("_pad0", offset_of!(DrawPush, _pad)),
        ("_pad1", offset_of!(DrawPush, _pad) + 4),
        ("parallax", offset_of!(DrawPush, parallax)),
    ]);
    check(gen::tonemap_frag::SPIRV, "tonemap.frag", "TonemapPush", &[("params", offset_of!(TonemapPush, params)), ("mode", offset_of!(TonemapPush, mode)), ("post", offset_of!(TonemapPush, post))]);
    check(gen::bloom_bright_comp::SPIRV, "bloom_bright.comp", "BloomPush", &[("params", offset_of!(BloomPush, params)), ("weights", offset_of!(BloomPush, weights))]);
    check(gen::exposure_adapt_comp::SPIRV, "exposure_adapt.comp", "ExposurePush", &[("params", offset_of!(ExposurePush, params)), ("flags", offset_of!(ExposurePush, flags))]);
    check(gen::sky_comp::SPIRV, "sky.comp", "SkyPush", &[("sun_dir", offset_of!(SkyPush, sun_dir)), ("sun_color", offset_of!(SkyPush, sun_color)), ("params", offset_of!(SkyPush, params))]);
    check(gen::debug_view_frag::SPIRV, "debug_view.frag", "DebugPush", &[("mode", offset_of!(DebugPush, mode)), ("params", offset_of!(DebugPush, params))]);
}

#[test]
fn block_sizes_match_reflection() {
    // The whole push block of each pipeline equals the Rust struct size.
    for (spv, size, file) in [
        (gen::gbuffer_vert::SPIRV, std::mem::size_of::<DrawPush>(), "gbuffer.vert"),
        (gen::tonemap_frag::SPIRV, std::mem::size_of::<TonemapPush>(), "tonemap.frag"),
        (gen::tonemap_bloom_auto_frag::SPIRV, std::mem::size_of::<TonemapPush>(), "tonemap_bloom_auto.frag"),
        (gen::bloom_bright_comp::SPIRV, std::mem::size_of::<BloomPush>(), "bloom_bright.comp"),
        (gen::bloom_blur_comp::SPIRV, std::mem::size_of::<BloomPush>(), "bloom_blur.comp"),
        (gen::exposure_adapt_comp::SPIRV, std::mem::size_of::<ExposurePush>(), "exposure_adapt.comp"),
        (gen::sky_comp::SPIRV, std::mem::size_of::<SkyPush>(), "sky.comp"),
        (gen::sky_cubemap_comp::SPIRV, std::mem::size_of::<SkyPush>(), "sky_cubemap.comp"),
        (gen::debug_view_frag::SPIRV, std::mem::size_of::<DebugPush>(), "debug_view.frag"),
    ] {
        let r = rspirv_reflect::Reflection::new_from_spirv(spv).expect("reflect");
        let pc = r.get_push_constant_range().expect("push range").expect("has push constants");
        assert_eq!((pc.offset + pc.size) as usize, size, "{file}: push block size");
    }
}

#[test]
fn volume_push_matches() {
    let fields = [
        ("origin", offset_of!(VolumePush, origin)),
        ("voxel_size", offset_of!(VolumePush, voxel_size)),
        ("dims", offset_of!(VolumePush, dims)),
        ("params", offset_of!(VolumePush, params)),
        ("tf_lo", offset_of!(VolumePush, tf_lo)),
        ("tf_hi", offset_of!(VolumePush, tf_hi)),
    ];
    for (spv, file) in [
        (gen::volume_march_frag::SPIRV, "volume_march.frag"),
        (gen::volume_accum_comp::SPIRV, "volume_accum.comp"),
        (gen::voxel_raster_geom::SPIRV, "voxel_raster.geom"),
        (gen::voxel_faces_comp::SPIRV, "voxel_faces.comp"),
        (gen::volume_occupancy_comp::SPIRV, "volume_occupancy.comp"),
    ] {
        check(spv, file, "VolumePush", &fields);
        let r = rspirv_reflect::Reflection::new_from_spirv(spv).expect("reflect");
        let pc = r.get_push_constant_range().expect("push range").expect("has push constants");
        assert_eq!((pc.offset + pc.size) as usize, std::mem::size_of::<VolumePush>(), "{file}: push block size");
    }
}

#[test]
fn voxel_shadow_push_matches() {
    let fields = [
        ("light_view_proj", offset_of!(VoxelShadowPush, light_view_proj)),
        ("origin", offset_of!(VoxelShadowPush, origin)),
        ("voxel_size", offset_of!(VoxelShadowPush, voxel_size)),
        ("params", offset_of!(VoxelShadowPush, params)),
    ];
    check(gen::voxel_shadow_geom::SPIRV, "voxel_shadow.geom", "VoxelShadowPush", &fields);
    let r = rspirv_reflect::Reflection::new_from_spirv(gen::voxel_shadow_geom::SPIRV).expect("reflect");
    let pc = r.get_push_constant_range().expect("push range").expect("has push constants");
    assert_eq!((pc.offset + pc.size) as usize, std::mem::size_of::<VoxelShadowPush>(), "voxel_shadow.geom: push block size");
}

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
        ("prev_model", offset_of!(GpuInstance, prev_model)),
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
    let shadow = gen::lighting_comp::variant(voxen::render::passes::lighting::LightingFeatures::SHADOW.bits()).expect("the shadow variant");
    check(shadow, "lighting.comp[WITH_SHADOWS]", "ShadowConstants", &[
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
        (gen::ibl_specular_comp::SPIRV, std::mem::size_of::<IblPush>(), "ibl_specular.comp"),
        (gen::ibl_capture_comp::SPIRV, std::mem::size_of::<SkyPush>(), "ibl_capture.comp"),
        (gen::taa_comp::SPIRV, std::mem::size_of::<TaaPush>(), "taa.comp"),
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
        ("iso_color", offset_of!(VolumePush, iso_color)),
        ("clip_box", offset_of!(VolumePush, clip_box)),
        ("window_axes", offset_of!(VolumePush, window_axes)),
        ("clip_plane", offset_of!(VolumePush, clip_plane)),
    ];
    for (spv, file) in [
        (gen::volume_march_frag::SPIRV, "volume_march.frag"),
        (gen::volume_accum_comp::SPIRV, "volume_accum.comp"),
        (gen::voxel_raster_geom::SPIRV, "voxel_raster.geom"),
    ] {
        check(spv, file, "VolumePush", &fields);
        let r = rspirv_reflect::Reflection::new_from_spirv(spv).expect("reflect");
        let pc = r.get_push_constant_range().expect("push range").expect("has push constants");
        assert_eq!((pc.offset + pc.size) as usize, std::mem::size_of::<VolumePush>(), "{file}: push block size");
    }
}

#[test]
fn volume_build_push_matches() {
    let fields = [
        ("dims", offset_of!(VolumeBuildPush, dims)),
        ("params", offset_of!(VolumeBuildPush, params)),
        ("lo", offset_of!(VolumeBuildPush, lo)),
        ("hi", offset_of!(VolumeBuildPush, hi)),
        ("lists", offset_of!(VolumeBuildPush, lists)),
        ("local", offset_of!(VolumeBuildPush, local)),
    ];
    for (spv, file) in [
        (gen::voxel_faces_comp::SPIRV, "voxel_faces.comp"),
        (gen::volume_occupancy_comp::SPIRV, "volume_occupancy.comp"),
        (gen::volume_occupancy_coarse_comp::SPIRV, "volume_occupancy_coarse.comp"),
    ] {
        check(spv, file, "VolumeBuildPush", &fields);
        let r = rspirv_reflect::Reflection::new_from_spirv(spv).expect("reflect");
        let pc = r.get_push_constant_range().expect("push range").expect("has push constants");
        assert_eq!((pc.offset + pc.size) as usize, std::mem::size_of::<VolumeBuildPush>(), "{file}: push block size");
    }
}

#[test]
fn voxel_shadow_push_matches() {
    let fields = [
        ("light_view_proj", offset_of!(VoxelShadowPush, light_view_proj)),
        ("origin", offset_of!(VoxelShadowPush, origin)),
        ("voxel_size", offset_of!(VoxelShadowPush, voxel_size)),
        ("params", offset_of!(VoxelShadowPush, params)),
        ("axes", offset_of!(VoxelShadowPush, axes)),
    ];
    check(gen::voxel_shadow_geom::SPIRV, "voxel_shadow.geom", "VoxelShadowPush", &fields);
    let r = rspirv_reflect::Reflection::new_from_spirv(gen::voxel_shadow_geom::SPIRV).expect("reflect");
    let pc = r.get_push_constant_range().expect("push range").expect("has push constants");
    assert_eq!((pc.offset + pc.size) as usize, std::mem::size_of::<VoxelShadowPush>(), "voxel_shadow.geom: push block size");
}

/// Rust layout of a shared struct: (name, [(field, offset)], size). Padding fields (`_pad*`)
/// are left out on both sides.
macro_rules! layout {
    ($t:ident { $($f:ident),* $(,)? }) => {
        (stringify!($t), vec![$((stringify!($f), offset_of!($t, $f))),*], std::mem::size_of::<$t>())
    };
}

/// Structs in `src/gpu_types.rs` that no GLSL block mirrors, with the reason.
const NOT_IN_GLSL: &[(&str, &str)] = &[("VoxelizeVertex", "vertex attributes (locations), not a GLSL struct")];

/// The `#[repr(C)]` structs of `src/gpu_types.rs` and their non-padding field names, read from
/// the source text, so a struct or field added there without a check below fails this test.
fn rust_structs() -> Vec<(String, Vec<String>)> {
    let src = include_str!("../src/gpu_types.rs");
    let mut out = Vec::new();
    let mut lines = src.lines().peekable();
    let mut repr_c = false;
    while let Some(l) = lines.next() {
        let t = l.trim();
        if t.starts_with("#[repr(C)]") {
            repr_c = true;
        } else if let Some(rest) = t.strip_prefix("pub struct ") {
            let name = rest.split(|c: char| !c.is_alphanumeric() && c != '_').next().unwrap_or("").to_string();
            let mut fields = Vec::new();
            for f in lines.by_ref() {
                let f = f.trim();
                if f.starts_with('}') {
                    break;
                }
                if let Some(field) = f.strip_prefix("pub ").and_then(|x| x.split(':').next()) {
                    if !field.starts_with("_pad") {
                        fields.push(field.trim().to_string());
                    }
                }
            }
            if repr_c {
                out.push((name, fields));
            }
            repr_c = false;
        } else if !t.starts_with("#[") && !t.starts_with("///") && !t.is_empty() {
            repr_c = false;
        }
    }
    out
}

/// Every `#[repr(C)]` struct shared with GLSL: the Rust fields are all listed, the struct is
/// found (by reflection) in at least one compiled shader, and in every shader that has it each
/// member's name and offset equal the Rust `offset_of!`, and the Rust size covers the block.
#[test]
fn every_shared_struct_matches_every_shader_that_uses_it() {
    let table = vec![
        layout!(FrameConstants { view_proj, inv_view_proj, view, viewport, ambient, background, camera, counts, fog, fog_rim }),
        layout!(GpuLight { position, direction, ambient, diffuse, specular, attenuation }),
        layout!(GpuInstance { model, normal, prev_model }),
        layout!(GpuMaterial { base_color, emissive, ambient, diffuse, specular, pbr, extra, flags }),
        layout!(ShadowConstants { light_view_proj, camera_offset, params, texel, cascade_view_proj, splits, cascade_texel, cascade, spot_view_proj, spot_lights, spot_texel, spot }),
        layout!(ShadowPush { light_view_proj, instance }),
        layout!(SsaoConstants { kernel, params, blur }),
        layout!(FxaaPush { params, texel }),
        layout!(DrawPush { instance, material, parallax }),
        layout!(TonemapPush { params, mode, post }),
        layout!(DebugPush { mode, params }),
        layout!(VoxelizeVertex { position, uv }),
        layout!(VoxelizePush { origin, voxel_size, dims, base_color, flags }),
        layout!(BloomPush { params, weights }),
        layout!(ExposurePush { params, flags }),
        layout!(ShadowPreviewPush { counts }),
        layout!(SkyPush { sun_dir, sun_color, params }),
        layout!(IblPush { params }),
        layout!(TaaPush { reproject, reproject_eye, jitter, params }),
        layout!(VolumePush { origin, voxel_size, dims, params, iso_color, clip_box, window_axes, clip_plane }),
        layout!(VoxelShadowPush { light_view_proj, origin, voxel_size, params, axes }),
        layout!(VolumeBuildPush { dims, params, lo, hi, lists, local }),
        layout!(GpuPoint { position, color, normal }),
        layout!(PointPush { origin, proj, params }),
        layout!(PointShadowPush { light_view_proj, origin, params }),
        layout!(TerrainChunkGpu { min, counts }),
        layout!(TerrainCullPush { planes, eye, frac, params }),
        layout!(TerrainDrawPush { eye, frac }),
        layout!(TerrainShadowPush { light_view_proj, eye, frac }),
    ];
    // 1. the table lists every struct and every field of src/gpu_types.rs
    let src = rust_structs();
    assert!(src.len() >= 18, "parsed only {} structs from src/gpu_types.rs", src.len());
    for (name, fields) in &src {
        let Some((_, listed, _)) = table.iter().find(|(n, _, _)| n == name) else {
            panic!("src/gpu_types.rs: struct {name} has no layout check in this test; add it to the table");
        };
        let listed: Vec<&str> = listed.iter().map(|(f, _)| *f).collect();
        assert_eq!(listed, fields.iter().map(String::as_str).collect::<Vec<_>>(), "{name}: the table's fields differ from src/gpu_types.rs");
    }
    // 2. every shader's reflected copy agrees
    type Structs = HashMap<String, Vec<(String, u32)>>;
    // every compiled variant of every shader (feature keys of e.g. lighting.comp)
    let reflected: Vec<(String, Structs)> =
        gen::ALL.iter().flat_map(|(file, variants)| variants.iter().map(move |(key, spv)| (format!("{file}[{key:#x}]"), reflect_structs(spv)))).collect();
    let mut problems = Vec::new();
    for (name, fields, size) in &table {
        let users: Vec<(&str, &Vec<(String, u32)>)> = reflected.iter().filter_map(|(f, m)| m.get(*name).map(|s| (f.as_str(), s))).collect();
        let exempt = NOT_IN_GLSL.iter().any(|(n, _)| n == name);
        if exempt {
            assert!(users.is_empty(), "{name} is exempt as {:?} but {} has it", NOT_IN_GLSL, users[0].0);
            continue;
        }
        if users.is_empty() {
            problems.push(format!("{name}: no compiled shader has this struct in a block"));
        }
        let want: Vec<(String, u32)> = fields.iter().map(|(f, o)| (f.to_string(), *o as u32)).collect();
        for (file, got) in users {
            let got: Vec<(String, u32)> = got.iter().filter(|(m, _)| !m.starts_with("_pad")).cloned().collect();
            if got != want {
                problems.push(format!("{file}: {name} members/offsets {got:?}, src/gpu_types.rs {want:?}"));
            }
            if let Some((_, last)) = got.last() {
                assert!((*last as usize) < *size, "{file}: {name} last member at {last} beyond the Rust size {size}");
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn point_splat_types_match() {
    check(gen::point_splat_vert::SPIRV, "point_splat.vert", "GpuPoint", &[
        ("position", offset_of!(GpuPoint, position)),
        ("color", offset_of!(GpuPoint, color)),
        ("normal", offset_of!(GpuPoint, normal)),
    ]);
    check(gen::point_splat_vert::SPIRV, "point_splat.vert", "PointPush", &[
        ("origin", offset_of!(PointPush, origin)),
        ("proj", offset_of!(PointPush, proj)),
        ("params", offset_of!(PointPush, params)),
    ]);
}

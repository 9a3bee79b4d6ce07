//! glTF 2.0 loader (.gltf with external or data: buffers, .glb). Buffers are read here; images
//! are NOT decoded here but returned as pending texture jobs.
#![deny(unsafe_code)]

use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::{DAffine3, DMat4, DQuat, DVec3, Vec3};
use gltf::accessor::{DataType, Dimensions};
use gltf::mesh::Mode;

use super::{percent_decode, LoadError, PendingTexture, TextureSource};
use crate::scene::camera::{yaw_pitch_from_direction, Camera, Projection};
use crate::scene::material::{AlphaMode, Material, MaterialMaps};
use crate::scene::mesh::{generate_flat_normals, generate_tangents, Mesh, Vertex};
use crate::scene::model::{walk_nodes, Model, Node};
use crate::scene::scene::Scene;
use crate::scene::texture::{Filter, SamplerDesc, TextureRef, Wrap};

/// Extensions this loader understands (a file that *requires* another one is rejected).
pub const SUPPORTED_REQUIRED_EXTENSIONS: &[&str] = &["KHR_materials_emissive_strength"];

fn read_uri(path: &Path, uri: &str, what: &str) -> Result<Vec<u8>, LoadError> {
    if uri.starts_with("data:") {
        gltf::buffer::Data::from_source(gltf::buffer::Source::Uri(uri), None)
            .map(|d| d.0)
            .map_err(|e| LoadError::malformed(path, format!("{what}: bad data URI: {e}")))
    } else {
        let p = referenced_path(path, uri, what)?;
        std::fs::read(&p).map_err(|e| LoadError::io(&p, e).in_file(path, what))
    }
}

/// The file a relative URI names (percent-decoded, inside the model's folder unless outside
/// paths are allowed); other URI schemes are unsupported.
fn referenced_path(path: &Path, uri: &str, what: &str) -> Result<PathBuf, LoadError> {
    if uri.contains(':') {
        return Err(LoadError::unsupported(path, format!("{what}: URI scheme of '{uri}' (only relative paths and data: URIs)")));
    }
    super::paths::resolve(path, &percent_decode(uri)).map_err(|r| LoadError::malformed(path, format!("{what}: {r}")))
}

/// The GLB header's total length must cover the 12-byte header and fit the file: the `gltf`
/// crate subtracts 12 from it unchecked (found by fuzzing: a length below 12 overflowed).
fn check_glb_header(path: &Path, b: &[u8]) -> Result<(), LoadError> {
    if !b.starts_with(b"glTF") {
        return Ok(());
    }
    if b.len() < 12 {
        return Err(LoadError::malformed(path, format!("truncated GLB: {} bytes, the header needs 12", b.len())));
    }
    let length = u32::from_le_bytes([b[8], b[9], b[10], b[11]]) as usize;
    if length < 12 {
        return Err(LoadError::malformed(path, format!("GLB header declares a total length of {length} bytes, less than the header itself (12)")));
    }
    if length > b.len() {
        return Err(LoadError::malformed(path, format!("truncated GLB: the header declares {length} bytes, the file has {}", b.len())));
    }
    Ok(())
}

/// Every index in the JSON (accessors, buffer views, buffers, images, samplers, textures,
/// materials, meshes, nodes, cameras) must name an existing object; checked before the `gltf`
/// crate's accessors, which unwrap them, are called. The message names the JSON path.
fn check_indices(root: &gltf::json::Root) -> Result<(), String> {
    fn idx<T>(at: &str, what: &str, i: gltf::json::Index<T>, len: usize) -> Result<(), String> {
        if i.value() < len {
            Ok(())
        } else {
            Err(format!("{at}: {what} {} does not exist (the file has {len})", i.value()))
        }
    }
    let (na, nv, nb) = (root.accessors.len(), root.buffer_views.len(), root.buffers.len());
    for (i, v) in root.buffer_views.iter().enumerate() {
        idx(&format!("bufferViews[{i}].buffer"), "buffer", v.buffer, nb)?;
    }
    for (i, a) in root.accessors.iter().enumerate() {
        if let Some(v) = a.buffer_view {
            idx(&format!("accessors[{i}].bufferView"), "bufferView", v, nv)?;
        }
        if let Some(sp) = &a.sparse {
            idx(&format!("accessors[{i}].sparse.indices.bufferView"), "bufferView", sp.indices.buffer_view, nv)?;
            idx(&format!("accessors[{i}].sparse.values.bufferView"), "bufferView", sp.values.buffer_view, nv)?;
        }
    }
    for (i, img) in root.images.iter().enumerate() {
        // The gltf crate's `Image::source` unwraps both: a bufferView image needs its mimeType,
        // and an image needs a uri or a bufferView (glTF 2.0 section 5.18).
        match (img.buffer_view, &img.uri) {
            (Some(v), _) => {
                idx(&format!("images[{i}].bufferView"), "bufferView", v, nv)?;
                if img.mime_type.is_none() {
                    return Err(format!("images[{i}]: an image in a bufferView needs a mimeType"));
                }
            }
            (None, Some(_)) => {}
            (None, None) => return Err(format!("images[{i}]: has neither a uri nor a bufferView")),
        }
    }
    for (i, t) in root.textures.iter().enumerate() {
        idx(&format!("textures[{i}].source"), "image", t.source, root.images.len())?;
        if let Some(sm) = t.sampler {
            idx(&format!("textures[{i}].sampler"), "sampler", sm, root.samplers.len())?;
        }
    }
    let nt = root.textures.len();
    for (i, m) in root.materials.iter().enumerate() {
        let pbr = &m.pbr_metallic_roughness;
        let infos = [
            ("pbrMetallicRoughness.baseColorTexture", pbr.base_color_texture.as_ref().map(|t| t.index)),
            ("pbrMetallicRoughness.metallicRoughnessTexture", pbr.metallic_roughness_texture.as_ref().map(|t| t.index)),
            ("emissiveTexture", m.emissive_texture.as_ref().map(|t| t.index)),
        ];
        for (field, t) in infos {
            if let Some(t) = t {
                idx(&format!("materials[{i}].{field}.index"), "texture", t, nt)?;
            }
        }
        if let Some(t) = &m.normal_texture {
            idx(&format!("materials[{i}].normalTexture.index"), "texture", t.index, nt)?;
        }
        if let Some(t) = &m.occlusion_texture {
            idx(&format!("materials[{i}].occlusionTexture.index"), "texture", t.index, nt)?;
        }
    }
    for (i, mesh) in root.meshes.iter().enumerate() {
        for (j, p) in mesh.primitives.iter().enumerate() {
            let at = format!("meshes[{i}].primitives[{j}]");
            for (sem, a) in &p.attributes {
                let name = match sem {
                    gltf::json::validation::Checked::Valid(s) => s.to_string(),
                    gltf::json::validation::Checked::Invalid => "?".into(),
                };
                idx(&format!("{at}.attributes.{name}"), "accessor", *a, na)?;
            }
            if let Some(a) = p.indices {
                idx(&format!("{at}.indices"), "accessor", a, na)?;
            }
            if let Some(m) = p.material {
                idx(&format!("{at}.material"), "material", m, root.materials.len())?;
            }
            for (k, t) in p.targets.iter().flatten().enumerate() {
                for a in [t.positions, t.normals, t.tangents].into_iter().flatten() {
                    idx(&format!("{at}.targets[{k}]"), "accessor", a, na)?;
                }
            }
        }
    }
    let nn = root.nodes.len();
    for (i, n) in root.nodes.iter().enumerate() {
        if let Some(m) = n.mesh {
            idx(&format!("nodes[{i}].mesh"), "mesh", m, root.meshes.len())?;
        }
        if let Some(c) = n.camera {
            idx(&format!("nodes[{i}].camera"), "camera", c, root.cameras.len())?;
        }
        for c in n.children.iter().flatten() {
            idx(&format!("nodes[{i}].children"), "node", *c, nn)?;
        }
    }
    for (i, sc) in root.scenes.iter().enumerate() {
        for n in &sc.nodes {
            idx(&format!("scenes[{i}].nodes"), "node", *n, nn)?;
        }
    }
    if let Some(sc) = root.scene {
        idx("scene", "scene", sc, root.scenes.len())?;
    }
    Ok(())
}

fn node_label(root: &gltf::json::Root, i: usize) -> String {
    match root.nodes.get(i).and_then(|n| n.name.as_deref()) {
        Some(name) => format!("node {i} '{name}'"),
        None => format!("node {i}"),
    }
}

/// glTF nodes must form disjoint trees (a forest): every node has at most one parent, no node
/// is its own ancestor, and scene roots have no parent. The error names the node.
fn check_forest(root: &gltf::json::Root) -> Result<(), String> {
    let n = root.nodes.len();
    let mut parent: Vec<Option<usize>> = vec![None; n];
    for (p, node) in root.nodes.iter().enumerate() {
        for c in node.children.iter().flatten() {
            let c = c.value();
            if c == p {
                return Err(format!("{} lists itself as a child (the node graph must be a forest)", node_label(root, c)));
            }
            if let Some(q) = parent[c] {
                let how = if q == p { "twice by the same parent".to_string() } else { format!("by {} and {}", node_label(root, q), node_label(root, p)) };
                return Err(format!("{} is a child {how} (the node graph must be a forest)", node_label(root, c)));
            }
            parent[c] = Some(p);
        }
    }
    // With at most one parent each, a node is on a cycle iff walking up never ends.
    let mut state = vec![0u8; n]; // 0 unknown, 1 on the current walk, 2 reaches a root
    for start in 0..n {
        let mut path = Vec::new();
        let mut i = start;
        loop {
            match state[i] {
                2 => break,
                1 => return Err(format!("{} is its own ancestor (a cycle; the node graph must be a forest)", node_label(root, i))),
                _ => {}
            }
            state[i] = 1;
            path.push(i);
            match parent[i] {
                Some(p) => i = p,
                None => break,
            }
        }
        for j in path {
            state[j] = 2;
        }
    }
    for (s, sc) in root.scenes.iter().enumerate() {
        let mut seen = std::collections::HashSet::new();
        for r in &sc.nodes {
            let r = r.value();
            if let Some(p) = parent[r] {
                return Err(format!("scene {s} lists {} as a root, but it is a child of {}", node_label(root, r), node_label(root, p)));
            }
            if !seen.insert(r) {
                return Err(format!("scene {s} lists {} twice", node_label(root, r)));
            }
        }
    }
    Ok(())
}

fn load_buffers(path: &Path, doc: &gltf::Document, mut blob: Option<Vec<u8>>) -> Result<Vec<Vec<u8>>, LoadError> {
    let mut out = Vec::new();
    for b in doc.buffers() {
        let what = format!("buffer {}{}", b.index(), b.name().map(|n| format!(" '{n}'")).unwrap_or_default());
        let data = match b.source() {
            gltf::buffer::Source::Bin => blob
                .take()
                .ok_or_else(|| LoadError::malformed(path, format!("{what} refers to the GLB binary chunk, which is missing")))?,
            gltf::buffer::Source::Uri(uri) => read_uri(path, uri, &what)?,
        };
        if data.len() < b.length() {
            return Err(LoadError::malformed(path, format!("{what} has {} bytes but declares byteLength {}", data.len(), b.length())));
        }
        out.push(data);
    }
    for v in doc.views() {
        let len = out.get(v.buffer().index()).map_or(0, |d| d.len());
        let end = v.offset().checked_add(v.length());
        if end.is_none_or(|e| e > len) {
            return Err(LoadError::malformed(
                path,
                format!(
                    "bufferView {} (offset {}, length {}) reads past the end of buffer {} ({len} bytes)",
                    v.index(),
                    v.offset(),
                    v.length(),
                    v.buffer().index()
                ),
            ));
        }
    }
    Ok(out)
}

fn check_range(path: &Path, ctx: &str, view: &gltf::buffer::View, offset: usize, count: usize, elem: usize) -> Result<(), LoadError> {
    let stride = view.stride().unwrap_or(elem);
    if stride < elem {
        return Err(LoadError::malformed(path, format!("{ctx}: byteStride {stride} is smaller than its element size {elem}")));
    }
    let need = count
        .checked_sub(1)
        .and_then(|c| stride.checked_mul(c))
        .and_then(|x| x.checked_add(elem))
        .and_then(|x| x.checked_add(offset));
    match need {
        Some(n) if n <= view.length() => Ok(()),
        _ => Err(LoadError::malformed(
            path,
            format!(
                "{ctx} reads past the end of its buffer (bufferView {}: needs {} bytes, has {})",
                view.index(),
                need.map_or("too many".to_string(), |n| n.to_string()),
                view.length()
            ),
        )),
    }
}

/// Checks type, count and byte range of an accessor so gltf's reader cannot misbehave.
fn check_accessor(path: &Path, acc: &gltf::Accessor, what: &str, dims: &[Dimensions], types: &[DataType]) -> Result<(), LoadError> {
    let ctx = format!("accessor {} ({what})", acc.index());
    if !dims.contains(&acc.dimensions()) || !types.contains(&acc.data_type()) {
        return Err(LoadError::malformed(
            path,
            format!("{ctx} has type {:?}/{:?}, expected one of {dims:?} with {types:?}", acc.dimensions(), acc.data_type()),
        ));
    }
    if acc.count() == 0 {
        return Err(LoadError::malformed(path, format!("{ctx} has count 0")));
    }
    match (acc.view(), acc.sparse()) {
        (Some(view), _) => check_range(path, &ctx, &view, acc.offset(), acc.count(), acc.size())?,
        (None, None) => return Err(LoadError::unsupported(path, format!("{ctx} has no bufferView (implicit zeros)"))),
        (None, Some(_)) => {}
    }
    if let Some(sp) = acc.sparse() {
        if sp.count() == 0 {
            return Err(LoadError::malformed(path, format!("{ctx}: sparse count is 0")));
        }
        let iv = sp.indices();
        check_range(path, &format!("{ctx} sparse indices"), &iv.view(), iv.offset(), sp.count(), iv.index_type().size())?;
        let vv = sp.values();
        check_range(path, &format!("{ctx} sparse values"), &vv.view(), vv.offset(), sp.count(), acc.size())?;
    }
    Ok(())
}

fn wrap(w: gltf::texture::WrappingMode) -> Wrap {
    match w {
        gltf::texture::WrappingMode::ClampToEdge => Wrap::ClampToEdge,
        gltf::texture::WrappingMode::MirroredRepeat => Wrap::MirroredRepeat,
        gltf::texture::WrappingMode::Repeat => Wrap::Repeat,
    }
}

/// glTF sampler → [`SamplerDesc`] (absent filters → linear with mipmaps).
pub fn sampler_desc(s: &gltf::texture::Sampler) -> SamplerDesc {
    use gltf::texture::{MagFilter, MinFilter};
    let mag = match s.mag_filter() {
        Some(MagFilter::Nearest) => Filter::Nearest,
        _ => Filter::Linear,
    };
    let (min, mip, mipmaps) = match s.min_filter() {
        Some(MinFilter::Nearest) => (Filter::Nearest, Filter::Nearest, false),
        Some(MinFilter::Linear) => (Filter::Linear, Filter::Linear, false),
        Some(MinFilter::NearestMipmapNearest) => (Filter::Nearest, Filter::Nearest, true),
        Some(MinFilter::LinearMipmapNearest) => (Filter::Linear, Filter::Nearest, true),
        Some(MinFilter::NearestMipmapLinear) => (Filter::Nearest, Filter::Linear, true),
        Some(MinFilter::LinearMipmapLinear) | None => (Filter::Linear, Filter::Linear, true),
    };
    SamplerDesc { wrap_u: wrap(s.wrap_s()), wrap_v: wrap(s.wrap_t()), mag, min, mip, mipmaps }
}

fn tex_ref(t: gltf::texture::Texture, tex_coord: u32, srgb: bool) -> TextureRef {
    TextureRef { texture: t.source().index(), sampler: sampler_desc(&t.sampler()), tex_coord, srgb }
}

fn material(m: &gltf::Material) -> Material {
    let pbr = m.pbr_metallic_roughness();
    let mut maps = MaterialMaps {
        base_color: pbr.base_color_texture().map(|i| tex_ref(i.texture(), i.tex_coord(), true)),
        metallic_roughness: pbr.metallic_roughness_texture().map(|i| tex_ref(i.texture(), i.tex_coord(), false)),
        emissive: m.emissive_texture().map(|i| tex_ref(i.texture(), i.tex_coord(), true)),
        ..Default::default()
    };
    let mut normal_scale = 1.0;
    if let Some(n) = m.normal_texture() {
        normal_scale = n.scale();
        maps.normal = Some(tex_ref(n.texture(), n.tex_coord(), false));
    }
    let mut occlusion_strength = 1.0;
    if let Some(o) = m.occlusion_texture() {
        occlusion_strength = o.strength();
        maps.occlusion = Some(tex_ref(o.texture(), o.tex_coord(), false));
    }
    let alpha_mode = match m.alpha_mode() {
        gltf::material::AlphaMode::Opaque => AlphaMode::Opaque,
        gltf::material::AlphaMode::Mask => AlphaMode::Mask { cutoff: m.alpha_cutoff().unwrap_or(0.5) },
        gltf::material::AlphaMode::Blend => AlphaMode::Blend,
    };
    let mut out = Material {
        name: m.name().map(str::to_string).unwrap_or_else(|| format!("material{}", m.index().unwrap_or(0))),
        base_color: pbr.base_color_factor(),
        metallic: pbr.metallic_factor(),
        roughness: pbr.roughness_factor(),
        emissive: m.emissive_factor(),
        emissive_strength: m.emissive_strength().unwrap_or(1.0),
        normal_scale,
        occlusion_strength,
        alpha_mode,
        double_sided: m.double_sided(),
        maps,
        ..Default::default()
    };
    out.derive_blinn_phong();
    out
}

fn triangle_list(path: &Path, ctx: &str, mode: Mode, idx: Vec<u32>) -> Result<Vec<u32>, LoadError> {
    match mode {
        Mode::Triangles => {
            if !idx.len().is_multiple_of(3) {
                return Err(LoadError::malformed(path, format!("{ctx}: {} indices is not a whole number of triangles", idx.len())));
            }
            Ok(idx)
        }
        Mode::TriangleStrip => Ok((0..idx.len().saturating_sub(2))
            .flat_map(|i| if i % 2 == 0 { [idx[i], idx[i + 1], idx[i + 2]] } else { [idx[i], idx[i + 2], idx[i + 1]] })
            .collect()),
        Mode::TriangleFan => {
            Ok((1..idx.len().saturating_sub(1)).flat_map(|i| [idx[i], idx[i + 1], idx[0]]).collect())
        }
        other => Err(LoadError::unsupported(path, format!("{ctx}: primitive mode {other:?} (only triangles)"))),
    }
}

fn primitive(
    path: &Path,
    buffers: &[Vec<u8>],
    mesh: &gltf::Mesh,
    prim: &gltf::Primitive,
    default_material: usize,
) -> Result<Mesh, LoadError> {
    let mesh_name = mesh.name().map(str::to_string).unwrap_or_else(|| format!("mesh{}", mesh.index()));
    let ctx = format!("mesh {} '{}' primitive {}", mesh.index(), mesh_name, prim.index());
    let get = |b: gltf::Buffer| buffers.get(b.index()).map(Vec::as_slice);
    let reader = prim.reader(get);
    let bad = |what: &str| LoadError::malformed(path, format!("{ctx}: cannot read {what}"));

    let pos_acc = prim
        .get(&gltf::Semantic::Positions)
        .ok_or_else(|| LoadError::malformed(path, format!("{ctx} has no POSITION attribute")))?;
    check_accessor(path, &pos_acc, &format!("{ctx} POSITION"), &[Dimensions::Vec3], &[DataType::F32])?;
    let positions: Vec<[f32; 3]> = reader.read_positions().ok_or_else(|| bad("POSITION"))?.collect();
    let n = positions.len();
    if n != pos_acc.count() || u32::try_from(n).is_err() {
        return Err(bad("POSITION (count mismatch)"));
    }
    let attr = |sem: gltf::Semantic, name: &str, dims: Dimensions, types: &[DataType]| -> Result<bool, LoadError> {
        match prim.get(&sem) {
            None => Ok(false),
            Some(acc) => {
                check_accessor(path, &acc, &format!("{ctx} {name}"), &[dims], types)?;
                if acc.count() != n {
                    return Err(LoadError::malformed(path, format!("{ctx}: {name} has {} elements, POSITION has {n}", acc.count())));
                }
                Ok(true)
            }
        }
    };
    let has_normals = attr(gltf::Semantic::Normals, "NORMAL", Dimensions::Vec3, &[DataType::F32])?;
    let has_uv = attr(gltf::Semantic::TexCoords(0), "TEXCOORD_0", Dimensions::Vec2, &[DataType::F32, DataType::U8, DataType::U16])?;
    let has_tangents = attr(gltf::Semantic::Tangents, "TANGENT", Dimensions::Vec4, &[DataType::F32])?;

    let mut vertices: Vec<Vertex> = positions.iter().map(|&p| Vertex { position: p, ..Default::default() }).collect();
    if has_normals {
        for (v, nrm) in vertices.iter_mut().zip(reader.read_normals().ok_or_else(|| bad("NORMAL"))?) {
            v.normal = nrm;
        }
    }
    if has_uv {
        for (v, uv) in vertices.iter_mut().zip(reader.read_tex_coords(0).ok_or_else(|| bad("TEXCOORD_0"))?.into_f32()) {
            v.uv = uv;
        }
    }
    if has_tangents && has_normals {
        for (v, t) in vertices.iter_mut().zip(reader.read_tangents().ok_or_else(|| bad("TANGENT"))?) {
            v.tangent = [t[0], t[1], t[2], if t[3] < 0.0 { -1.0 } else { 1.0 }];
        }
    }

    let indices: Vec<u32> = match prim.indices() {
        Some(acc) => {
            check_accessor(path, &acc, &format!("{ctx} indices"), &[Dimensions::Scalar], &[DataType::U8, DataType::U16, DataType::U32])?;
            let idx: Vec<u32> = reader.read_indices().ok_or_else(|| bad("indices"))?.into_u32().collect();
            if let Some((i, v)) = idx.iter().enumerate().find(|(_, &v)| v as usize >= n) {
                return Err(LoadError::malformed(
                    path,
                    format!("{ctx}: index #{i} = {v} is out of range (vertex count {n}, accessor {})", acc.index()),
                ));
            }
            idx
        }
        None => (0..n as u32).collect(),
    };
    let mut indices = triangle_list(path, &ctx, prim.mode(), indices)?;
    if !has_normals {
        let (v, i) = generate_flat_normals(&vertices, &indices);
        vertices = v;
        indices = i;
    }
    if !(has_tangents && has_normals) {
        generate_tangents(&mut vertices, &indices);
    } else {
        // supplied tangents: repair any non-finite/zero ones
        for v in &mut vertices {
            let t = Vec3::from_slice(&v.tangent[..3]);
            if !t.is_finite() || t.length_squared() < 1e-12 {
                let nrm = Vec3::from(v.normal).normalize_or(Vec3::Y);
                let t = nrm.any_orthonormal_vector();
                v.tangent = [t.x, t.y, t.z, 1.0];
            }
        }
    }
    let material = prim.material().index().unwrap_or(default_material);
    let name = if mesh.primitives().len() > 1 { format!("{mesh_name}#{}", prim.index()) } else { mesh_name };
    Ok(Mesh::new(name, vertices, indices, material))
}

fn node_local(t: gltf::scene::Transform) -> DAffine3 {
    let m = match t {
        gltf::scene::Transform::Matrix { matrix } => {
            let m = DMat4::from_cols_array_2d(&matrix.map(|c| c.map(f64::from)));
            DAffine3::from_mat4(m)
        }
        gltf::scene::Transform::Decomposed { translation, rotation, scale } => {
            let q = DQuat::from_xyzw(rotation[0] as f64, rotation[1] as f64, rotation[2] as f64, rotation[3] as f64);
            let q = if q.is_finite() && q.length_squared() > 1e-24 { q.normalize() } else { DQuat::IDENTITY };
            DAffine3::from_scale_rotation_translation(
                Vec3::from(scale).as_dvec3(),
                q,
                Vec3::from(translation).as_dvec3(),
            )
        }
    };
    if m.is_finite() {
        m
    } else {
        DAffine3::IDENTITY
    }
}

fn image_source(path: &Path, buffers: &[Vec<u8>], img: &gltf::Image) -> Result<(TextureSource, String), LoadError> {
    let label = format!("image {}", img.index());
    let origin = || PathBuf::from(format!("{}#image{}", path.display(), img.index()));
    match img.source() {
        gltf::image::Source::View { view, mime_type } => {
            let bytes = buffers
                .get(view.buffer().index())
                .and_then(|b| b.get(view.offset()..view.offset().checked_add(view.length())?))
                .ok_or_else(|| LoadError::malformed(path, format!("{label}: bufferView {} out of range", view.index())))?;
            let name = img.name().map(str::to_string).unwrap_or_else(|| format!("image{}", img.index()));
            Ok((TextureSource::Embedded { origin: origin(), bytes: Arc::from(bytes), mime: Some(mime_type.to_string()) }, name))
        }
        gltf::image::Source::Uri { uri, mime_type } => {
            if uri.starts_with("data:") {
                let bytes = read_uri(path, uri, &label)?;
                let mime = mime_type
                    .map(str::to_string)
                    .or_else(|| uri.strip_prefix("data:").and_then(|r| r.split([';', ',']).next()).map(str::to_string));
                let name = img.name().map(str::to_string).unwrap_or_else(|| format!("image{}", img.index()));
                Ok((TextureSource::Embedded { origin: origin(), bytes: Arc::from(bytes), mime }, name))
            } else {
                let file = referenced_path(path, uri, &label)?;
                let name = img.name().map(str::to_string).unwrap_or_else(|| uri.to_string());
                Ok((TextureSource::File(file), name))
            }
        }
    }
}

/// Loads a .gltf or .glb file (see the module docs).
pub fn load(path: &Path) -> Result<(Scene, Vec<PendingTexture>), LoadError> {
    let bytes = std::fs::read(path).map_err(|e| LoadError::io(path, e))?;
    load_bytes(path, &bytes)
}

/// Loads a .gltf or .glb held in memory; `path` names it in errors and anchors its relative
/// URIs (the fuzz targets call this).
pub fn load_bytes(path: &Path, bytes: &[u8]) -> Result<(Scene, Vec<PendingTexture>), LoadError> {
    check_glb_header(path, bytes)?;
    let gltf::Gltf { document: raw, blob } =
        gltf::Gltf::from_slice_without_validation(bytes).map_err(|e| LoadError::malformed(path, format!("invalid glTF: {e}")))?;
    let json = raw.into_json();
    check_indices(&json).map_err(|r| LoadError::malformed(path, r))?;
    check_forest(&json).map_err(|r| LoadError::malformed(path, r))?;
    let doc = gltf::Document::from_json(json).map_err(|e| LoadError::malformed(path, e.to_string()))?;
    for ext in doc.extensions_required() {
        if !SUPPORTED_REQUIRED_EXTENSIONS.contains(&ext) {
            return Err(LoadError::unsupported(path, format!("required extension {ext}")));
        }
    }
    let buffers = load_buffers(path, &doc, blob)?;
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("gltf").to_string();
    let mut scene = Scene::new(stem.clone());

    scene.materials = doc.materials().map(|m| material(&m)).collect();
    let default_material = scene.materials.len();
    let mut needs_default = false;

    // one Mesh per primitive; mesh_prims[glTF mesh] = our mesh indices
    let mut mesh_prims: Vec<Vec<usize>> = Vec::new();
    for mesh in doc.meshes() {
        let mut ids = Vec::new();
        for prim in mesh.primitives() {
            let m = primitive(path, &buffers, &mesh, &prim, default_material)?;
            needs_default |= m.material == default_material;
            ids.push(scene.meshes.len());
            scene.meshes.push(m);
        }
        mesh_prims.push(ids);
    }
    if needs_default {
        scene.materials.push(Material::default());
    }

    scene.nodes = doc
        .nodes()
        .map(|n| Node {
            name: n.name().map(str::to_string).unwrap_or_else(|| format!("node{}", n.index())),
            local: node_local(n.transform()),
            children: n.children().map(|c| c.index()).collect(),
            meshes: n.mesh().and_then(|m| mesh_prims.get(m.index()).cloned()).unwrap_or_default(),
        })
        .collect();

    let roots: Vec<usize> = match doc.default_scene().or_else(|| doc.scenes().next()) {
        Some(s) => s.nodes().map(|n| n.index()).collect(),
        None => {
            let mut is_child = vec![false; scene.nodes.len()];
            for n in &scene.nodes {
                for &c in &n.children {
                    if let Some(x) = is_child.get_mut(c) {
                        *x = true;
                    }
                }
            }
            (0..scene.nodes.len()).filter(|&i| !is_child[i]).collect()
        }
    };

    // cameras placed by their nodes
    let json = doc.as_json();
    let node_cams: Vec<Option<usize>> = doc.nodes().map(|n| n.camera().map(|c| c.index())).collect();
    let mut issues = Vec::new();
    let mut cams = Vec::new();
    walk_nodes(
        &scene.nodes,
        &roots,
        DMat4::IDENTITY,
        |n, world| {
            let Some(ci) = node_cams.get(n).copied().flatten() else { return };
            let Some(jc) = json.cameras.get(ci) else { return };
            let projection = if let Some(p) = &jc.perspective {
                Projection::Perspective { fov_y: p.yfov, near: p.znear }
            } else if let Some(o) = &jc.orthographic {
                Projection::Orthographic { half_height: o.ymag, near: o.znear, far: o.zfar }
            } else {
                return;
            };
            let fwd = world.transform_vector3(DVec3::NEG_Z);
            let (yaw, pitch) = yaw_pitch_from_direction(fwd);
            let name = jc.name.clone().unwrap_or_else(|| scene.nodes[n].name.clone());
            cams.push(Camera::new(name, world.transform_point3(DVec3::ZERO), yaw, pitch, projection));
        },
        &mut issues,
    );
    if let Some(first) = issues.first() {
        log::warn!("{}: node graph problems skipped: {first:?} ({} total)", path.display(), issues.len());
    }
    scene.cameras = cams;
    scene.models.push(Model::new(stem, roots));

    let mut pending = Vec::new();
    for img in doc.images() {
        let (source, name) = image_source(path, &buffers, &img)?;
        pending.push(PendingTexture { index: img.index(), source, name, owner: path.to_path_buf() });
        scene.textures.push(None);
    }
    Ok((scene, pending))
}

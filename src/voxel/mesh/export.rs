//! Mesh exporters: glTF 2.0 (`.gltf` with an embedded base64 buffer, or binary `.glb`) and
//! Wavefront OBJ with vertex colours. glTF output is POSITION (with min/max), NORMAL (unit),
//! COLOR_0 (normalised RGBA8, with the cube-mesh AO factor multiplied into RGB) and u32 indices;
//! it passes the Khronos glTF-Validator (tests/voxel_io.rs runs it when node is available).

use std::fmt::Write as _;
use std::path::Path;

use super::Mesh;
use crate::voxel::io::IoError;

fn base64(data: &[u8]) -> String {
    const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(data.len().div_ceil(3) * 4);
    for c in data.chunks(3) {
        let n = (c[0] as u32) << 16 | (*c.get(1).unwrap_or(&0) as u32) << 8 | *c.get(2).unwrap_or(&0) as u32;
        s.push(T[(n >> 18) as usize & 63] as char);
        s.push(T[(n >> 12) as usize & 63] as char);
        s.push(if c.len() > 1 { T[(n >> 6) as usize & 63] as char } else { '=' });
        s.push(if c.len() > 2 { T[n as usize & 63] as char } else { '=' });
    }
    s
}

/// Builds the glTF JSON document and the binary buffer for `mesh`.
pub fn gltf_document(mesh: &Mesh, uri: Option<String>) -> Result<(serde_json::Value, Vec<u8>), String> {
    if mesh.vertices.is_empty() || mesh.indices.is_empty() {
        return Err("empty mesh".into());
    }
    let n = mesh.vertices.len();
    let mut bin = Vec::with_capacity(n * 28 + mesh.indices.len() * 4);
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    for v in &mesh.vertices {
        for k in 0..3 {
            lo[k] = lo[k].min(v.position[k]);
            hi[k] = hi[k].max(v.position[k]);
            bin.extend_from_slice(&v.position[k].to_le_bytes());
        }
    }
    let normals_at = bin.len();
    for v in &mesh.vertices {
        let l = (v.normal[0] * v.normal[0] + v.normal[1] * v.normal[1] + v.normal[2] * v.normal[2]).sqrt();
        let nn = if l > 0.0 { v.normal.map(|c| c / l) } else { [0.0, 0.0, 1.0] };
        for c in nn {
            bin.extend_from_slice(&c.to_le_bytes());
        }
    }
    let colors_at = bin.len();
    for v in &mesh.vertices {
        let ao = 0.4 + 0.6 * v.ao.clamp(0.0, 1.0);
        bin.extend_from_slice(&[
            (v.color[0] as f32 * ao) as u8,
            (v.color[1] as f32 * ao) as u8,
            (v.color[2] as f32 * ao) as u8,
            v.color[3],
        ]);
    }
    let indices_at = bin.len();
    for i in &mesh.indices {
        bin.extend_from_slice(&i.to_le_bytes());
    }
    let total = bin.len();
    let mut buffer = serde_json::json!({ "byteLength": total });
    if let Some(u) = uri {
        buffer["uri"] = serde_json::Value::String(u);
    }
    let doc = serde_json::json!({
        "asset": { "version": "2.0", "generator": "voxen voxel exporter" },
        "scene": 0,
        "scenes": [ { "nodes": [0] } ],
        "nodes": [ { "mesh": 0, "name": "voxels" } ],
        "meshes": [ { "primitives": [ {
            "attributes": { "POSITION": 0, "NORMAL": 1, "COLOR_0": 2 },
            "indices": 3, "material": 0, "mode": 4 } ] } ],
        "materials": [ { "pbrMetallicRoughness": { "baseColorFactor": [1.0, 1.0, 1.0, 1.0], "metallicFactor": 0.0, "roughnessFactor": 1.0 } } ],
        "buffers": [ buffer ],
        "bufferViews": [
            { "buffer": 0, "byteOffset": 0, "byteLength": normals_at, "target": 34962 },
            { "buffer": 0, "byteOffset": normals_at, "byteLength": colors_at - normals_at, "target": 34962 },
            { "buffer": 0, "byteOffset": colors_at, "byteLength": indices_at - colors_at, "target": 34962 },
            { "buffer": 0, "byteOffset": indices_at, "byteLength": total - indices_at, "target": 34963 }
        ],
        "accessors": [
            { "bufferView": 0, "componentType": 5126, "count": n, "type": "VEC3", "min": lo, "max": hi },
            { "bufferView": 1, "componentType": 5126, "count": n, "type": "VEC3" },
            { "bufferView": 2, "componentType": 5121, "normalized": true, "count": n, "type": "VEC4" },
            { "bufferView": 3, "componentType": 5125, "count": mesh.indices.len(), "type": "SCALAR" }
        ]
    });
    Ok((doc, bin))
}

/// Writes `.gltf` (embedded buffer) or `.glb` by extension.
pub fn write_gltf(path: &Path, mesh: &Mesh) -> Result<(), IoError> {
    let glb = path.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("glb"));
    let out = if glb {
        let (doc, bin) = gltf_document(mesh, None).map_err(|m| IoError::other(path, m))?;
        let mut json = doc.to_string().into_bytes();
        while json.len() % 4 != 0 {
            json.push(b' ');
        }
        let mut bin = bin;
        while bin.len() % 4 != 0 {
            bin.push(0);
        }
        let total = 12 + 8 + json.len() + 8 + bin.len();
        let mut o = Vec::with_capacity(total);
        o.extend_from_slice(b"glTF");
        o.extend_from_slice(&2u32.to_le_bytes());
        o.extend_from_slice(&(total as u32).to_le_bytes());
        o.extend_from_slice(&(json.len() as u32).to_le_bytes());
        o.extend_from_slice(b"JSON");
        o.extend_from_slice(&json);
        o.extend_from_slice(&(bin.len() as u32).to_le_bytes());
        o.extend_from_slice(b"BIN\0");
        o.extend_from_slice(&bin);
        o
    } else {
        let (doc, bin) = gltf_document(mesh, None).map_err(|m| IoError::other(path, m))?;
        let mut doc = doc;
        doc["buffers"][0]["uri"] = serde_json::Value::String(format!("data:application/octet-stream;base64,{}", base64(&bin)));
        serde_json::to_vec_pretty(&doc).map_err(|e| IoError::other(path, e.to_string()))?
    };
    std::fs::write(path, out).map_err(|e| IoError::Io { path: path.to_path_buf(), source: e })
}

/// Writes OBJ with `v x y z r g b` vertex colours (0..1) and normals.
pub fn write_obj(path: &Path, mesh: &Mesh) -> Result<(), IoError> {
    let mut s = String::with_capacity(mesh.vertices.len() * 64 + mesh.indices.len() * 8);
    s.push_str("# voxen voxel mesh\n");
    for v in &mesh.vertices {
        let c = v.color.map(|c| c as f32 / 255.0);
        let _ = writeln!(s, "v {} {} {} {:.4} {:.4} {:.4}", v.position[0], v.position[1], v.position[2], c[0], c[1], c[2]);
    }
    for v in &mesh.vertices {
        let _ = writeln!(s, "vn {} {} {}", v.normal[0], v.normal[1], v.normal[2]);
    }
    for t in mesh.indices.chunks_exact(3) {
        let _ = writeln!(s, "f {0}//{0} {1}//{1} {2}//{2}", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    std::fs::write(path, s).map_err(|e| IoError::Io { path: path.to_path_buf(), source: e })
}

/// Writes a mesh by extension: `.gltf`, `.glb` or `.obj`.
pub fn write_mesh(path: &Path, mesh: &Mesh) -> Result<(), IoError> {
    match path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase()).as_deref() {
        Some("obj") => write_obj(path, mesh),
        Some("gltf") | Some("glb") => write_gltf(path, mesh),
        _ => Err(IoError::other(path, "unknown mesh format (expected .gltf, .glb or .obj)")),
    }
}

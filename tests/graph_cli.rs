//! `voxen graph`: the frame graph of the demo as DOT (parsed by Graphviz's `dot -Tsvg`) and JSON.
mod common;
use std::process::Command;

#[test]
fn graph_demo_dot_renders_with_graphviz_and_json_lists_the_passes() {
    if common::gpu().is_none() {
        return;
    }
    let dir = common::temp_dir("graph_cli");
    let (dot, json) = (dir.join("g.dot"), dir.join("g.json"));
    let out = Command::new(env!("CARGO_BIN_EXE_voxen"))
        .args(["graph", "demo", "--size", "64x36", "--dot"])
        .arg(&dot)
        .arg("--json")
        .arg(&json)
        .output()
        .expect("run voxen");
    assert!(out.status.success(), "voxen graph failed: {}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&dot).expect("dot file");
    assert!(text.starts_with("digraph") && text.contains("gbuffer") && text.contains("tonemap"), "{text}");
    // Resources carry their format and size; accesses are edge labels.
    assert!(text.contains("D32_SFLOAT 64x36") && text.contains("label=\"ColorWrite"), "{text}");
    let svg = Command::new("dot").arg("-Tsvg").arg(&dot).output().unwrap_or_else(|e| {
        panic!("cannot run `dot` ({e}): install Debian's `graphviz` package (scripts/install-deps.sh does)")
    });
    assert!(svg.status.success(), "dot -Tsvg rejected the graph: {}", String::from_utf8_lossy(&svg.stderr));
    assert!(String::from_utf8_lossy(&svg.stdout).contains("<svg"), "no SVG from dot");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).expect("json file")).expect("valid JSON");
    let passes = v["passes"].as_array().expect("passes");
    assert!(passes.iter().any(|p| p["id"] == "lighting" && p["live"] == true), "{v}");
    let resources = v["resources"].as_array().expect("resources");
    assert!(resources.iter().any(|r| r["kind"] == "persistent" && r["name"] == "shadow.map"), "the static shadow map is a persistent resource");
    assert!(resources.iter().all(|r| r["bytes"].is_u64()));
}

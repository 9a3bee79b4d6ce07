#!/bin/sh
# Takes the README's viewer screenshots with voxen itself under Xvfb (`--screenshot-after`:
# the window as shown, scene and developer UI). Run from the repository root after
# `cargo build`: sh docs/images/take-screenshots.sh (VOXEN=path picks another binary)
set -eu
voxen=${VOXEN:-target/debug/voxen}
out=docs/images
tmp=$(mktemp -d)
Xvfb :91 -screen 0 1920x1080x24 -nolisten tcp >/dev/null 2>&1 &
xvfb=$!
trap 'kill $xvfb; rm -rf "$tmp"' EXIT
sleep 1
shot() { # NAME OPEN-TOOLS-JSON EXTRA-ARGS...
    name=$1; open=$2; shift 2
    printf '{"open": [%s]}\n' "$open" >"$tmp/$name.json"
    DISPLAY=:91 "$voxen" view demo --size 1024x576 --ui-layout "$tmp/$name.json" --screenshot-after 30 "$out/$name.png" "$@"
}
shot viewer_tools '"Lights", "Materials", "Profiler"'
# Node 4 is the brick pillar: the Scene tool shows it selected, the view its gizmo.
shot viewer_scene '"Scene"' --select-node 4
printf 'view = "normal"\n[debug]\nsplit_enabled = true\nsplit = 0.55\n' >"$tmp/xray.toml"
shot viewer_xray '"Xray"' --settings "$tmp/xray.toml"
# The ShadowMap tool with its preview of the three cascades.
printf '[cascades]\nenabled = true\ncount = 3\n' >"$tmp/cascades.toml"
shot viewer_shadow_map '"ShadowMap"' --settings "$tmp/cascades.toml"
# The meshed terrain with chunk LOD from above, without and with the LOD tint (headless).
for tint in "" --lod-tint; do
    name=terrain_lod${tint:+_tint}
    "$voxen" render terrain --mode meshed $tint --size 960x540 --camera 0,110,0 --look-at 220,0,-220 --out "$out/$name.png"
done

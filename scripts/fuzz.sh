#!/usr/bin/env bash
# Fuzzes every loader for SECONDS each (default 600), seeded from fuzz/seeds/, ../shared/assets (or
# $VOXEN_ASSETS) plus fuzz/regressions/<target>/.
#
# With cargo-fuzz installed (`cargo install cargo-fuzz`), the libFuzzer targets in fuzz/ run
# (coverage-guided). libFuzzer needs nightly compiler flags; RUSTC_BOOTSTRAP=1 lets the stable
# toolchain accept them. Crashes land in fuzz/artifacts/<target>/: copy them to
# fuzz/regressions/<target>/ so that `cargo test --test fuzz_regressions` replays them.
# Without cargo-fuzz, examples/fuzz_mutate.rs (random mutation, no coverage feedback) runs
# instead and writes findings to fuzz/regressions/<target>/ itself.
#
# Usage: scripts/fuzz.sh [SECONDS] [TARGET...]   targets: gltf obj vox dat nrrd nrrd_gzip ply slice image settings tf
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-600}
# cargo-fuzz build flags: -O (release, no debug assertions) by default, the profile
# `cargo fuzz build -O` makes; FUZZ_FLAGS=-a adds overflow checks and debug assertions (a second
# full build of every dependency, about an hour on two cores).
flags=${FUZZ_FLAGS:--O}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(gltf obj vox dat nrrd nrrd_gzip ply slice image settings tf)
assets=${VOXEN_ASSETS:-../shared/assets}
exts() {
    case "$1" in
        gltf) echo "gltf glb" ;; obj) echo "obj" ;; vox) echo "vox" ;; dat) echo "dat" ;;
        nrrd) echo "nrrd nhdr" ;; nrrd_gzip) echo "gz" ;; ply) echo "ply" ;; slice) echo "tif tiff png" ;;
        image) echo "png jpg jpeg tga" ;; settings) echo "toml" ;; tf) echo "json" ;;
        *) echo "unknown target $1" >&2; exit 2 ;;
    esac
}
seeds() {
    local t=$1 e max=4M
    case "$t" in image|ply|slice|nrrd_gzip) max=64k ;; vox) max=256k ;; esac
    for e in $(exts "$t"); do
        find fuzz/seeds/"$t" "$assets" assets -type f -iname "*.$e" -size -"$max" 2>/dev/null | sort | head -n 40 || true
    done
    [ -d "fuzz/regressions/$t" ] && find "fuzz/regressions/$t" -type f | sort
    return 0
}
if cargo fuzz --version >/dev/null 2>&1; then
    for t in "${targets[@]}"; do
        corpus=fuzz/corpus/$t
        mkdir -p "$corpus"
        seeds "$t" | while read -r f; do cp "$f" "$corpus/" 2>/dev/null || true; done
        (cd fuzz && RUSTC_BOOTSTRAP=1 cargo fuzz run $flags "$t" "corpus/$t" -- -max_total_time="$secs" -rss_limit_mb=4096 -print_final_stats=1)
    done
else
    echo "fuzz.sh: cargo-fuzz not found; running the mutation fuzzer (examples/fuzz_mutate.rs)" >&2
    cargo build --example fuzz_mutate
    bin=target/debug/examples/fuzz_mutate
    for t in "${targets[@]}"; do
        mapfile -t s < <(seeds "$t")
        "$bin" "$t" "$secs" "${s[@]}"
    done
fi

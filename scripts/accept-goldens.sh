#!/usr/bin/env bash
# Copies the golden images proposed by `VOXEN_BLESS=1 cargo test ...` from
# target/test-out/proposed/ into tests/golden/. Look at each <name>.review.png
# (reference | proposed | FLIP map) first. Arguments: names to accept (default: all).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ -n "${CI:-}" ]; then
    echo "accept-goldens: refused when CI is set" >&2
    exit 2
fi
dir=target/test-out/proposed
[ -d "$dir" ] || { echo "accept-goldens: nothing proposed ($dir missing)" >&2; exit 2; }
if [ $# -gt 0 ]; then names=("$@"); else names=(); for f in "$dir"/*.png; do case "$f" in *.review.png) ;; *) n=$(basename "$f" .png); names+=("$n");; esac; done; fi
for n in "${names[@]}"; do
    src="$dir/$n.png"
    [ -f "$src" ] || { echo "accept-goldens: no proposed $src" >&2; exit 2; }
    cp "$src" "tests/golden/$n.png"
    rm -f "$src" "$dir/$n.review.png"
    echo "accepted tests/golden/$n.png"
done

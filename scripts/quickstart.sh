#!/usr/bin/env bash
# The README's main command: install, build and run the main job, one collision of the
# reference set-up, ending with where its results and picture are.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
out="${1:-runs/reference}"
./build/release/fragsim run examples/reference.toml --out "$out" ${FRAGSIM_FORCE:+--force}
echo "results in $out: summary.json, energy.csv, breaks.csv, final.png (open it), final.svg"

#!/usr/bin/env bash
# The README's main command: install, build and run the main job, the quick
# damage-to-fragmentation study, ending with where its report is.
# Run it again and it resumes (or, when done, only redraws the report).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
./build/release/fragsim study --preset quick --out "${1:-studies/quick}"

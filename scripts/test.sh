#!/usr/bin/env bash
# The README's test command: install, build, run the whole test suite, then check that the
# mutation script still works (3 mutants, each of which a test must kill; docs/TESTING.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
ctest --preset release
python3 scripts/mutate.py --list >/dev/null
python3 scripts/mutate.py --smoke --build-dir build/release

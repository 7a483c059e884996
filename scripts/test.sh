#!/usr/bin/env bash
# The README's test command, the one that tells a user the install works: install the
# Debian packages, build, and run the whole test suite (`ctest --preset release`: the
# GoogleTest suite, the Python module's pytest suite, the foreign readers of the run files,
# the viewer in headless Chromium, the install and the .deb). Under 10 minutes on two quiet
# cores. The deep stages (smoke mutants, sanitizers, fuzzing, soak, kill campaign) are in
# scripts/test_deep.sh, which .ci/run runs after this one. Each stage prints its time.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/stages.sh
stage "install (scripts/setup.sh)" bash scripts/setup.sh
stage "build (release)" bash scripts/build.sh
stage "tests (ctest)" ctest --preset release -j "$(nproc)"
stages_done

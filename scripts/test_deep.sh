#!/usr/bin/env bash
# The contributors' deep checks, after scripts/test.sh (which builds build/release): the
# mutation script still applies and its 3 smoke mutants are killed (docs/TESTING.md), the
# whole suite again under AddressSanitizer and UndefinedBehaviorSanitizer, 30 s of each
# libFuzzer target, a soak of 50 random collisions and a study killed 20 times
# (docs/RELIABILITY.md). .ci/run runs it after scripts/test.sh. Each stage prints its time.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/stages.sh
[ -x build/release/fragsim ] || { echo "test_deep.sh: run scripts/test.sh first (it builds build/release)"; exit 2; }
mutants() {
  local list
  # A stale mutant (its anchor no longer in the source) fails the stage, and is named.
  if ! list=$(python3 scripts/mutate.py --list); then
    echo "$list" | grep -v " ok "
    return 1
  fi
  python3 scripts/mutate.py --smoke --build-dir build/release
}
asan() {
  cmake --preset asan >/dev/null
  cmake --build --preset asan -j "$(nproc)"
  ctest --preset asan
}
fuzz() {
  local target
  for target in config study overlap body frames; do
    echo "fuzz: ${target}"
    bash scripts/fuzz.sh "${target}" 30
  done
}
stage "smoke mutants" mutants
stage "sanitizers (asan preset)" asan
stage "fuzzing (5 x 30 s)" fuzz
stage "soak (50 collisions)" python3 scripts/soak.py 50
stage "kill campaign (20 kills)" python3 scripts/kill_campaign.py --kills 20
stages_done

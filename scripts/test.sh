#!/usr/bin/env bash
# The README's test command: install, build, run the whole test suite, then check that the
# mutation script still works (3 mutants, each of which a test must kill; docs/TESTING.md),
# then the whole suite again under AddressSanitizer and UndefinedBehaviorSanitizer, then fuzz
# each libFuzzer target for 30 s, soak 50 random collisions and kill a study 20 times.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
ctest --preset release
python3 scripts/mutate.py --list >/dev/null
python3 scripts/mutate.py --smoke --build-dir build/release
# The whole suite under ASan, UBSan and LSan, halt_on_error (docs/RELIABILITY.md).
cmake --preset asan >/dev/null
cmake --build --preset asan -j "$(nproc)"
ctest --preset asan
# Each fuzz target for 30 s under ASan and UBSan (docs/RELIABILITY.md).
for target in config study overlap body frames; do
  echo "fuzz: ${target}"
  bash scripts/fuzz.sh "${target}" 30
done
# 50 random collisions, and a study killed 20 times (docs/RELIABILITY.md).
python3 scripts/soak.py 50
python3 scripts/kill_campaign.py --kills 20

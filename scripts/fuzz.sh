#!/usr/bin/env bash
# Runs one libFuzzer target for SECONDS seconds on its seed corpus (fuzz/corpus/TARGET),
# with AddressSanitizer and UndefinedBehaviorSanitizer; new inputs that reach new code go
# to build/fuzz/corpus/TARGET, a crash to build/fuzz/crash-*. Exit status non-zero on a
# finding. Targets: config, study, overlap, body, frames (fuzz/fuzz_TARGET.cpp).
#   bash scripts/fuzz.sh overlap 30
set -euo pipefail
cd "$(dirname "$0")/.."
target=${1:?usage: scripts/fuzz.sh TARGET SECONDS (targets: config study overlap body frames)}
seconds=${2:-30}
[ -f "fuzz/fuzz_${target}.cpp" ] || { echo "fuzz.sh: no target '${target}' (fuzz/fuzz_${target}.cpp)" >&2; exit 2; }
command -v clang++ >/dev/null || { echo "fuzz.sh: needs clang++ (apt-get install clang)" >&2; exit 2; }
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)" --target "fuzz_${target}" >/dev/null
mkdir -p "build/fuzz/corpus/${target}"
dict=()
[ -f "fuzz/${target}.dict" ] && dict=(-dict="fuzz/${target}.dict")
ASAN_OPTIONS=halt_on_error=1:detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  "build/fuzz/fuzz_${target}" "build/fuzz/corpus/${target}" "fuzz/corpus/${target}" "${dict[@]}" \
  -max_total_time="${seconds}" -artifact_prefix=build/fuzz/ -print_final_stats=1 2>&1 | tail -25

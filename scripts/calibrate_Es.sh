#!/usr/bin/env bash
# Measures the crack surface energy E_s = sum E_R / sum N_broken (STUDY.md section 1)
# for the current material defaults at R = 20 cm, a = 1 cm, over collisions at
# eta = 0.3, 0.5, 0.7, 1.0 (v0 from the target E_s = 1.4e6 erg). docs/MATERIAL.md
# records how the default Y_b was chosen with it.
# Usage: scripts/calibrate_Es.sh OUT_DIR [extra fragsim --set overrides...]
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:?usage: calibrate_Es.sh OUT_DIR [--set key=value ...]}"
shift
bin=${FRAGSIM_BIN:-./build/release/fragsim}
# v0 = eta * sqrt(2 N_c E_s / M) with N_c = 7268 beams and M = 2512.5 g of the seed-1 pair.
jobs=()
for eta in 0.3 0.5 0.7 1.0; do
  v0=$(python3 -c "print(round($eta * (2 * 7268 * 1.4e6 / 2512.5) ** 0.5, 1))")
  "$bin" run examples/reference.toml --set collision.v0="$v0" "$@" -q --out "$out/eta$eta" &
  jobs+=($!)
  if (( ${#jobs[@]} >= $(nproc) )); then wait "${jobs[0]}"; jobs=("${jobs[@]:1}"); fi
done
wait
python3 - "$out" <<'PY'
import json, sys, glob
ER = NB = 0
for f in sorted(glob.glob(sys.argv[1] + "/eta*/summary.json")):
    d = json.load(open(f))
    o = d["outcome"]
    ER += o["E_R_erg"]; NB += o["broken"]
    print(f"{f}: v0 = {d['inputs']['collision']['v0']} cm/s, broken {o['broken']}, E_R/broken = {o['E_R_per_break_erg']:.4e} erg, "
          f"eps_R = {o['eps_R']:.4f}, {d['run']['end']}, ledger error {d['ledger']['rel_error']:.3e}, wall {d['run']['wall_s']:.0f} s")
print(f"pooled E_s = {ER / NB:.4e} erg over {NB} broken beams")
PY
